"""Hand-off to structural analysis: the fiber orientation per element in an FE solver's format."""
