"""The report (docs/report.md): the paper's reference numbers (:mod:`.paper`), the tables and
computed sentences of the notebooks, one module per notebook (:mod:`.answer` and
:mod:`.field_and_fleet` for the first, :mod:`.routes`, :mod:`.analyses`, :mod:`.planner`,
:mod:`.campaign`, :mod:`.missions`, :mod:`.tradeoffs`; the display helpers they share in
:mod:`.display`), data sources (:mod:`.provenance`), figures (:mod:`.images`), the offline
interactive map (:mod:`.map`) and the rendering into one HTML file (:mod:`.render`). The
notebooks use these names as ``report.<name>``."""

from dronego.report.analyses import (
    headline_table,
    k_ranking,
    learning_gains,
    learning_sentence,
    learning_table,
    linear,
    our_headlines,
    p_value,
)
from dronego.report.answer import (
    answer_bases_table,
    deliveries_table,
    delivery_sentence,
    delivery_timetable,
    delivery_warnings,
    files_text,
    first_day_sentence,
    first_day_table,
    operation_warnings,
    plan_files_table,
    plans_over_limits,
    target_hours_table,
    warnings_text,
)
from dronego.report.campaign import (
    campaign_sentence,
    campaign_table,
    clock_sentence,
    windows_sentence,
)
from dronego.report.display import (
    say,
    table,
    value_span,
)
from dronego.report.field_and_fleet import (
    field_key_figures,
    items_summary,
    plan_summary,
    range_comparison,
    reach_sentence,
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
from dronego.report.missions import (
    flight_plan_sentence,
    flight_plan_table,
    read_plan_tables,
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
    ANSWER_SECTIONS,
    PARTS,
    SECTIONS,
    render_notebooks,
)
from dronego.report.routes import (
    pair_comparison,
)
from dronego.report.tradeoffs import (
    bases_k_table,
    container_mix_table,
    reasons_text,
    recommendation_sentence,
)

__all__ = [
    "ANSWER_SECTIONS",
    "OSM_ATTRIBUTION",
    "PAPER_BEST_CCR",
    "PAPER_HEADLINES",
    "PAPER_RANGES",
    "PARTS",
    "SECTIONS",
    "answer_bases_table",
    "bases_k_table",
    "campaign_sentence",
    "campaign_table",
    "clock_sentence",
    "compact_image",
    "container_mix_table",
    "deliveries_table",
    "delivery_sentence",
    "delivery_timetable",
    "delivery_warnings",
    "field_background",
    "field_key_figures",
    "figure_html",
    "files_text",
    "first_day_sentence",
    "first_day_table",
    "flight_plan_sentence",
    "flight_plan_table",
    "headline_table",
    "interactive_map",
    "items_summary",
    "k_ranking",
    "learning_gains",
    "learning_sentence",
    "learning_table",
    "linear",
    "manifest_table",
    "operation_warnings",
    "our_headlines",
    "p_value",
    "pair_comparison",
    "paper_experiment",
    "plan_files_table",
    "plan_summary",
    "planned_chosen_routes",
    "planner_sentence",
    "planner_table",
    "plans_over_limits",
    "progress_sentence",
    "provenance_table",
    "range_comparison",
    "reach_sentence",
    "read_plan_tables",
    "reasons_text",
    "recommendation_sentence",
    "reconnaissance_text",
    "render_notebooks",
    "say",
    "show_image",
    "table",
    "target_hours_table",
    "value_span",
    "warnings_text",
    "windows_sentence",
]
