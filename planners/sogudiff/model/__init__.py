"""The noise network, the diffusion schedule, the guidance combination and the checkpoint format."""
