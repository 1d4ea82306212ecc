"""Independent peers used to cross-validate and benchmark cabiso (optional)."""
