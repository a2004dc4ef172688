# Jupyter Book 1 configuration of the uavstudy book.
title: "uavstudy: a reproduction of AI Algorithm for Predicting and Optimizing Trajectory of UAV Swarm"
author: The uavstudy contributors
copyright: "2026"
logo: ""
only_build_toc_files: true
exclude_patterns: [_build, reruns, .venv, .pytest_cache, "**/.*", "**.ipynb_checkpoints", data, benchmarks,
                   tests, uavstudy, book/_ext]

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
  # A rerun's book names its changed parameters here (book/_ext/studybook.py fills it in).
  announcement: ""

latex:
  # uavstudy book --pdf: XeLaTeX reads the book's Unicode (Debian packages: uavstudy.book.TEX_PACKAGES)
  latex_engine: xelatex
  # Sphinx's own LaTeX classes: sphinx-jupyterbook-latex's needs bbm (texlive-fonts-extra, 1.4 GB)
  use_jupyterbook_latex: false
  latex_documents:
    targetname: uavstudy.tex

launch_buttons:
  notebook_interface: jupyterlab
  binderhub_url: ""
  colab_url: ""
  thebe: false

sphinx:
  extra_extensions:
    # MathJax 3 served from the build (_static/mathjax), so the book reads offline
    - sphinx-mathjax-offline
    # exercises and solutions; solutions fold with sphinx-togglebutton
    - sphinx_exercise
    # the API reference, from the numpydoc docstrings
    - sphinx.ext.autodoc
    - sphinx.ext.autosummary
    - numpydoc
  local_extensions:
    # offline pages, folded or removed solutions, rerun banners, the record's tables
    studybook: book/_ext
  config:
    bibtex_reference_style: author_year
    html_show_copyright: false
    # the PDF's index with makeindex (TeX Live's), not xindy (one more Debian package)
    latex_use_xindy: false
    # light unless the reader switches (an empty mode is a console error in the theme)
    html_context:
      default_mode: light
    nb_merge_streams: true
    numfig: true
    suppress_warnings: ["mystnb.unknown_mime_type"]
    # no remote require.js or widget manager: the book has no live widgets
    nb_ipywidgets_js: {}
    # the student edition (uavstudy book --student) sets this to true
    hide_solutions: false
    exercise_style: solution_follow_exercise
    # API reference: summaries without generated stub pages, signatures with their types
    autosummary_generate: false
    autodoc_member_order: bysource
    autodoc_typehints: signature
    numpydoc_show_class_members: false
    numpydoc_xref_param_type: false
    # Other projects' types cannot be linked offline (no intersphinx inventories).
    nitpick_ignore_regex:
      - ["py:(class|data|obj|exc)", "(numpy|np|pandas|pd|pathlib|matplotlib|networkx|scipy|os|abc|typing|collections)([.].*)?"]
      - ["py:(class|data|obj)", "ArrayLike|NDArray"]
    # Private helpers (a leading underscore) are not part of the reference.
      - ["py:(class|data|obj|func)", "uavstudy([.][a-z]+)*[.]_.*"]
