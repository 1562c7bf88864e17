# learner/: see docs/architecture.md
