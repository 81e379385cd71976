"""robustarms.eval (see DESIGN.md §1)."""
