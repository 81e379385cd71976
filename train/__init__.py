"""robustarms.train (see DESIGN.md §1)."""
