"""Hydra configs of the sampling optimiser (add with hydra.searchpath=[pkg://tampkit_sampling.conf])."""
