# Jupyter Book 1 configuration of the uavstudy book.
title: "uavstudy: a reproduction of AI Algorithm for Predicting and Optimizing Trajectory of UAV Swarm"
author: The uavstudy contributors
copyright: "2026"
logo: ""
only_build_toc_files: true
exclude_patterns: [_build, reruns, .venv, .pytest_cache, "**/.*", "**.ipynb_checkpoints", data, benchmarks, tests, uavstudy]

execute:
  # The stored outputs are the record: papermill writes them, nbval checks them.
  execute_notebooks: "off"

bibtex_bibfiles:
  - book/references.bib

parse:
  myst_enable_extensions:
    - amsmath
    - colon_fence
    - dollarmath
    - deflist
    - substitution

repository:
  url: https://github.com/uavstudy/uavstudy
  path_to_book: "."
  branch: main

html:
  use_repository_button: false
  use_issues_button: false
  use_edit_page_button: false
  use_download_button: true
  home_page_in_navbar: true

launch_buttons:
  notebook_interface: jupyterlab
  binderhub_url: ""
  colab_url: ""
  thebe: false

sphinx:
  config:
    bibtex_reference_style: author_year
    html_show_copyright: false
    nb_merge_streams: true
    numfig: true
    suppress_warnings: ["mystnb.unknown_mime_type"]
