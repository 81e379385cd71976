"""robustarms.baselines (see DESIGN.md §1)."""
