"""cardinal's command line: a thin click front end over :mod:`spline`."""
