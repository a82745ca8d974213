"""The memo to HELP, Inc.'s CEO (Part 2 of the problem; docs/model.md section 14): at most two
pages written from the run's results alone — the recommended system, where the containers go,
the delivery plan, when the roads will be filmed, the trade-offs and the warnings — as markdown
(:mod:`dronego.memo.compose`) and as a PDF (:mod:`dronego.memo.pdf`), written by
:func:`dronego.memo.run.run_memo`."""
