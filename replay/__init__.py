"""Reading, validating and comparing recorded runs."""
