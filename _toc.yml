# Table of contents of the uavstudy book.
format: jb-book
root: book/intro
parts:
  - caption: Preamble
    chapters:
      - file: book/run_it_yourself
      - file: book/teaching
      - file: book/cluster
  - caption: What the study finds
    chapters:
      # the verdicts come first (issue 10): every claim of the paper beside our number
      - file: notebooks/08_reproduction_summary
  - caption: Foundations
    chapters:
      - file: notebooks/01_data_generation
  - caption: Trajectory prediction
    chapters:
      - file: notebooks/02_activation_comparison
      - file: notebooks/03_adaptoswelligauss_ablations
      # beyond the paper (issue 27): the networks on a task that is not linear
      - file: notebooks/10_nonlinear_prediction
  - caption: Collision handling
    chapters:
      - file: notebooks/04_icdab_safe_radius
  - caption: The study's own take-off
    chapters:
      - file: notebooks/05_takeoff_planner
      - file: notebooks/06_safe_as_flown
      - file: notebooks/07_swarm_scaling
  - caption: Going further
    chapters:
      - file: notebooks/09_extending_the_study
  - caption: Reference
    chapters:
      - file: book/architecture
      - file: book/methods
      - file: book/glossary
      - file: book/reproducibility
      - file: book/api
        sections:
          - file: book/api/data
          - file: book/api/prediction
          - file: book/api/icdab
          - file: book/api/takeoff
          - file: book/api/studies
          - file: book/api/sweep
          - file: book/api/paper
          - file: book/api/reproduction
          - file: book/api/book
          - file: book/json_records
      - file: book/how_to_cite
      - file: book/references
