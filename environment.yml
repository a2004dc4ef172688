# The conda route to the study's environment: conda env create -f environment.yml
name: uavstudy
channels:
  - conda-forge
dependencies:
  - python=3.11
  - numpy>=1.26,<3
  - scipy>=1.11,<2
  - pandas>=2.1,<4
  - matplotlib>=3.8,<4
  - tqdm>=4.66,<5
  - networkx>=3.2,<4
  - threadpoolctl>=3.1,<4
  - numba>=0.63,<1
  - dask>=2024.8,<2027
  - distributed>=2024.8,<2027
  - bokeh>=3.1,<4
  - jupyter-book>=1.0.4.post1,<2
  - sphinx>=7,<8
  - myst-nb>=1.1,<2
  - sphinxcontrib-bibtex>=2.6,<3
  - papermill>=2.6,<3
  - jupyterlab>=4.1,<5
  - ipykernel>=6.29,<8
  - sphinx-exercise>=1.2.1,<1.3
  - sphinx-togglebutton>=0.4.5,<0.5
  - numpydoc>=1.8,<1.12
  # the architecture page draws the package's import graph (book/_ext/architecture.py)
  - grimp>=3.5,<4
  - pytest>=8,<10
  - nbval>=0.11,<0.12
  # chapter 10's baselines (ridge, kernel ridge, a Gaussian process, an MLP with Adam) and
  # the tests of FitnetRegressor
  - scikit-learn>=1.6,<2
  - pyyaml>=6,<7
  # the layers contract of pyproject.toml, checked by tests/test_architecture.py
  - import-linter>=2.1,<3
  - pip
  - pip:
      # not on conda-forge: MathJax served from the build, and the browser driver
      - sphinx-mathjax-offline==0.0.2
      - playwright>=1.66,<1.67
      # the take-off baselines (ORCA) and the flight model's cross-check (RotorPy)
      - pyrvo>=0.4.3,<0.5
      - rotorpy>=3.0,<4
      - -e .
