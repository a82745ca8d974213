"""Per-base flight briefings (issue 23): a printable PDF per base (a map zoomed to the base's
reach with the first day's sorties, then the sortie table, the container's contents and the
delivery drone's reach) and a zip per base with its QGroundControl plans, its KML and the
PDF, for teams that work offline."""
