"""The report (docs/report.md): the paper's reference numbers (:mod:`.paper`), the tables and
computed sentences of the notebooks (:mod:`.tables`; of the planner's section :mod:`.planner`,
of the campaign's :mod:`.campaign`),
data sources (:mod:`.provenance`), figures (:mod:`.images`), the offline interactive map
(:mod:`.map`) and the rendering into one HTML file (:mod:`.render`). The notebooks use these
names as ``report.<name>``."""

from dronego.report.campaign import (
    campaign_sentence,
    campaign_table,
)
from dronego.report.images import (
    compact_image,
    show_image,
)
from dronego.report.map import (
    field_background,
    figure_html,
    interactive_map,
    planned_chosen_routes,
)
from dronego.report.paper import (
    PAPER_BEST_CCR,
    PAPER_HEADLINES,
    PAPER_RANGES,
    paper_experiment,
)
from dronego.report.planner import (
    planner_sentence,
    planner_table,
    progress_sentence,
    reconnaissance_text,
)
from dronego.report.provenance import (
    OSM_ATTRIBUTION,
    manifest_table,
    provenance_table,
)
from dronego.report.render import (
    SECTIONS,
    render_notebooks,
)
from dronego.report.tables import (
    field_key_figures,
    headline_table,
    items_summary,
    k_ranking,
    learning_gains,
    learning_sentence,
    learning_table,
    linear,
    our_headlines,
    p_value,
    pair_comparison,
    plan_summary,
    range_comparison,
    reach_sentence,
    say,
    table,
    value_span,
)

__all__ = [
    "OSM_ATTRIBUTION",
    "PAPER_BEST_CCR",
    "PAPER_HEADLINES",
    "PAPER_RANGES",
    "SECTIONS",
    "campaign_sentence",
    "campaign_table",
    "compact_image",
    "field_background",
    "field_key_figures",
    "figure_html",
    "headline_table",
    "interactive_map",
    "items_summary",
    "k_ranking",
    "learning_gains",
    "learning_sentence",
    "learning_table",
    "linear",
    "manifest_table",
    "our_headlines",
    "p_value",
    "pair_comparison",
    "paper_experiment",
    "plan_summary",
    "planned_chosen_routes",
    "planner_sentence",
    "planner_table",
    "progress_sentence",
    "provenance_table",
    "range_comparison",
    "reach_sentence",
    "reconnaissance_text",
    "render_notebooks",
    "say",
    "show_image",
    "table",
    "value_span",
]
