"""The demonstrations: their generation (demos, a Hydra app), the training data set (dataset), the
progress-matched filter (filters) and the data card (card)."""
