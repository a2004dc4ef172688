# Table of contents of the uavstudy book.
format: jb-book
root: book/intro
parts:
  - caption: Preamble
    chapters:
      - file: book/how_to_run
      - file: book/cluster
  - caption: Foundations
    chapters:
      - file: notebooks/01_data_generation
  - caption: Trajectory prediction
    chapters:
      - file: notebooks/02_activation_comparison
      - file: notebooks/03_adaptoswelligauss_ablations
  - caption: Collision handling
    chapters:
      - file: notebooks/04_icdab_safe_radius
  - caption: Other
    chapters:
      - file: notebooks/05_reproduction_summary
      - file: book/references
