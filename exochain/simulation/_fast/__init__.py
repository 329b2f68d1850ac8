"""simulation/_fast."""
