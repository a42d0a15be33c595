# Jupyter Book 1 configuration. `make book` builds it with warnings as errors.
title: "Depth Control of ROVs by Feedback Linearization"
author: "The rovlib authors"
copyright: "2026"
only_build_toc_files: true
exclude_patterns: [_build, .venv, node_modules, _vendor, README.md, bench, tests, .pytest_cache, "**/.ipynb_checkpoints"]

execute:
  execute_notebooks: force
  timeout: 300
  allow_errors: false
  stderr_output: error

parse:
  myst_enable_extensions: [amsmath, colon_fence, deflist, dollarmath, html_image, substitution]

bibtex_bibfiles:
  - book/references.bib

# Where the book's source lives: the repository button and the launch buttons build their links from it.
repository:
  url: https://github.com/rov-depth-control/rov-depth-book
  path_to_book: .
  branch: main

# Launch buttons open a chapter on a live kernel. An instructor sets jupyterhub_url to the course's own hub.
launch_buttons:
  notebook_interface: jupyterlab
  binderhub_url: https://mybinder.org
  jupyterhub_url: https://hub.example.edu
  colab_url: https://colab.research.google.com

html:
  use_repository_button: true
  use_issues_button: true
  use_edit_page_button: false

sphinx:
  # Offline: `make book` copies MathJax, require.js and the widget manager from the pinned npm packages into
  # _vendor/ (see the Makefile); the paths below are relative to _static/ in the built HTML. If _vendor/ is
  # incomplete (no npm), book/_ext/offline_assets.py restores the CDN defaults and says so in one line.
  local_extensions:
    offline_assets: book/_ext
  extra_extensions:
    - sphinx.ext.autodoc
    - sphinx.ext.napoleon
    - sphinx_exercise
  config:
    html_static_path: [_vendor, book/_ext/static]
    html_css_files: [rov-book.css]
    # the browser asks every page for an icon; without one it logs a 404 in the console
    html_favicon: book/_ext/static/favicon.svg
    # MathJax also typesets $$...$$ in HTML outputs (python-control's transfer functions), as Jupyter does
    myst_mathjax_classes: "tex2jax_process|mathjax_process|math|output_area|text_html"
    mathjax_path: mathjax/tex-chtml.js
    # the theme starts in light mode (no console error about an empty mode); readers can still switch
    html_context:
      default_mode: light
    nb_ipywidgets_js:
      requirejs/require.js: {}
      html-manager/widgets-offline.js: {}
      html-manager/embed-amd.js: {}
    nb_execution_raise_on_error: true
    nb_merge_streams: true
    bibtex_reference_style: author_year
    napoleon_google_docstring: false
    napoleon_numpy_docstring: true
    napoleon_use_ivar: true
    autodoc_member_order: bysource
    autodoc_typehints: none
    add_module_names: false
    html_show_sourcelink: false
