site_name: robustarms
site_description: Gymnasium environments of underactuated robot arms, robust controllers and learned agents, scored on the same terms
docs_dir: docs
site_dir: build/docs-site
theme:
  name: mkdocs
nav:
  - Home: index.md
  - Environments: environments.md
  - Evaluation: evaluation.md
  - Seeds and intervals: seeds.md
  - Training: training.md
  - Hyperparameters (the A/B history): hyperparameters.md
  - Speed: speed.md
  - Design notes: design.md
  - Results of 2026-12-18 (superseded): results_2026-12-18.md
validation:
  links:
    not_found: warn
    absolute_links: warn
    unrecognized_links: warn
