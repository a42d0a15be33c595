# GENERATED from _config.yml by `make student`: no solutions, no copied sources. Edit _config.yml.
# Jupyter Book 1 configuration. `make book` builds it with warnings as errors.
title: "Depth Control of ROVs by Feedback Linearization"
author: "The rovlib authors"
copyright: "2026 The rovlib authors"
only_build_toc_files: true
exclude_patterns: [_build, .venv, node_modules, _vendor, README.md, bench, tests, .pytest_cache, "**/.ipynb_checkpoints"]

execute:
  # off: the book shows the outputs `make notebooks` stored, which strict nbval in `make test` checks by running every
  # chapter again; the prose's {eval}`prose.name` roles read the results stored with them (book/_ext/inline_notebooks.py;
  # JupyterLab's jupyterlab-myst shows the same stored results and evaluates the roles again in the reader's kernel)
  execute_notebooks: "off"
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

# Launch buttons open a chapter on a live kernel: Binder builds binder/ (the pinned environment); Colab runs the
# chapter's first cell, which installs rovlib from repository.url above (tools/colab_cell.py writes that cell).
# A course sets jupyterhub_url to its own hub (with nbgitpuller; README: "Teaching with it"); empty, no hub button.
launch_buttons:
  notebook_interface: jupyterlab
  binderhub_url: https://mybinder.org
  jupyterhub_url: ""
  colab_url: https://colab.research.google.com

# The PDF (`make pdf`, `jupyter-book build . --builder pdflatex`; sphinx-jupyterbook-latex typesets it with XeLaTeX):
# one file, _build/latex/book.pdf. The LaTeX options are under sphinx.config below (latex_*).
latex:
  latex_documents:
    targetname: book.tex

html:
  # the licences (LICENSE, LICENSE-TEXT), on every page; the PDF states them in the introduction
  extra_footer: >-
    <p>Text and figures: <a href="https://creativecommons.org/licenses/by/4.0/">CC BY 4.0</a>.
    Code (rovlib, the labs, the tools): BSD 3-Clause. See LICENSE and LICENSE-TEXT in the repository.</p>
  use_repository_button: true
  use_issues_button: true
  use_edit_page_button: false

sphinx:
  # config's dictionaries add to those Jupyter Book builds from this file (html_theme_options below adds to the
  # theme options of html: and launch_buttons:) instead of replacing them
  recursive_update: true
  # Offline: `make book` copies MathJax's fonts, require.js and the widget manager from the pinned npm packages into
  # _vendor/ (see the Makefile); the paths below are relative to _static/ in the built HTML. The math is typeset at
  # build time (book/_ext/build_math.py, MathJax in Node), so no page loads mathjax_path. If _vendor/ is
  # incomplete (no npm), book/_ext/offline_assets.py restores the CDN defaults and says so in one line.
  local_extensions:
    offline_assets: book/_ext
    print_edition: book/_ext
    accessible_html: book/_ext
    inline_notebooks: book/_ext
    exercise_numbers: book/_ext
    answers: book/_ext
  extra_extensions:
    - sphinx.ext.autodoc
    - sphinx.ext.napoleon
    - sphinx_exercise
  config:
    # Student edition: sphinx-exercise leaves every {solution} out of the built files, no page source (which holds
    # the solutions) is copied and no page offers one for download. _config-student.yml is this file with these three
    # values flipped (make student regenerates it; tests/browser/test_editions.py checks that nothing else differs).
    hide_solutions: true
    html_copy_source: false
    # the theme's download buttons (.ipynb, .md: the copied sources); the student edition has no sources to offer
    html_theme_options:
      use_download_button: false
    html_static_path: [_vendor, book/_ext/static]
    html_css_files: [rov-book.css]
    # the browser asks every page for an icon; without one it logs a 404 in the console
    html_favicon: book/_ext/static/favicon.svg
    # MathJax also typesets $$...$$ in HTML outputs (python-control's transfer functions), as Jupyter does
    myst_mathjax_classes: "tex2jax_process|mathjax_process|math|output_area|text_html"
    mathjax_path: mathjax/tex-chtml.js
    # the theme follows the reader's system colour mode (prefers-color-scheme); readers can still switch
    html_context:
      default_mode: auto
    nb_ipywidgets_js:
      requirejs/require.js: {}
      html-manager/widgets-offline.js: {}
      html-manager/embed-amd.js: {}
    nb_execution_raise_on_error: true
    # The answer boxes (book/_ext/answers.py): a chapter's answers spec that does not match its exercises is a
    # warning (an error with -W) when true; false logs it only, while not every chapter publishes its answers yet.
    rov_answers_strict: false
    # the only inline roles the chapters use: a number their Prose object formatted (rovlib.prose)
    nb_eval_name_regex: '^prose\.[A-Za-z_][A-Za-z0-9_]*$'
    nb_merge_streams: true
    bibtex_reference_style: author_year
    # the bibliography labels its entries as the text cites them, "Author, year" (book/_ext/bib_labels.py)
    bibtex_default_style: author_year_labels
    napoleon_google_docstring: false
    napoleon_numpy_docstring: true
    napoleon_use_ivar: true
    autodoc_member_order: bysource
    autodoc_typehints: none
    add_module_names: false
    html_show_sourcelink: false
    # PDF (make pdf). jupyterBook.cls wants bbm.sty (only in the 1.4 GB texlive-fonts-extra): a two-line shim
    # (\mathbbm as \mathbb) is copied beside the .tex instead. The index is sorted by makeindex, not xindy. Long code
    # lines wrap, also inside words, instead of running off the page; tables and figures stay inside the margins.
    latex_additional_files: [book/_ext/latex/bbm.sty]
    latex_use_xindy: false
    latex_show_urls: footnote
    # Markdown outputs (rovlib's tables) are parsed as MyST, so that the PDF gets real tables; the HTML builders
    # keep choosing the same outputs' text/html.
    nb_render_markdown_format: myst
    latex_elements:
      papersize: a4paper
      pointsize: 11pt
      # printed one-sided: chapters start on the next page, not the next right-hand one (no blank pages)
      extraclassoptions: openany,oneside
      # tables in small print; book/_ext/print_edition.py sizes their columns for it
      preamble: |
        \makeatletter
        \g@addto@macro\sphinxattablestart{\footnotesize}
        \g@addto@macro\sphinxatlongtablestart{\footnotesize}
        \makeatother
      sphinxsetup: "verbatimwrapslines=true, verbatimforcewraps=true, verbatimmaxoverfull=1, verbatimhintsturnover=false"
