"""The figures the documentation publishes: collected from one run's results
(:mod:`~dronego.published.collect`), kept in docs/results.json, and rendered into
docs/results.md and the README's headline table (:mod:`~dronego.published.render`,
``python -m dronego.published``, run by ``make reproduce``)."""
