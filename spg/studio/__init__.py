"""The studio: a local web page to build demonstrations by hand, learn them and watch the result."""
