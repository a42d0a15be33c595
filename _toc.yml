# Table of contents: one notebook per chapter, in parts.
format: jb-book
root: book/intro
parts:
  - caption: Getting started
    chapters:
      - file: book/notation
      - file: book/instructors
  - caption: The plant and the nonlinear controller
    chapters:
      - file: notebooks/01-heave-model
      - file: notebooks/02-feedback-linearization
  - caption: Linear outer loops
    chapters:
      - file: notebooks/03-ziegler-nichols
      - file: notebooks/04-pole-placement
      - file: notebooks/05-lqr
  - caption: Checking the paper
    chapters:
      - file: notebooks/06-comparison
      - file: book/errata
  - caption: Beyond the paper
    chapters:
      - file: notebooks/07-minimum-time
      - file: notebooks/08-two-degree-of-freedom
      - file: notebooks/09-robustness
      - file: notebooks/10-real-vehicle
      - file: notebooks/11-sliding-mode
      - file: notebooks/12-model-predictive-control
  - caption: Reference
    chapters:
      - file: book/api
      - file: book/bibliography
