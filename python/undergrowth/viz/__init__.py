"""Pictures of what undergrowth sees: PNG figures (matplotlib), later Rerun and MCAP."""
