"""Performance comparisons against peer libraries (not part of the test suite)."""
