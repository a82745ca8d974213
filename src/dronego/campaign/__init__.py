"""The reconnaissance campaign over time (docs/model.md section 10): candidate sorties per
base (:mod:`~dronego.campaign.pools`), their schedule and coverage curve
(:mod:`~dronego.campaign.schedule`)."""
