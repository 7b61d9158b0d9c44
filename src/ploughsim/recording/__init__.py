"""One row of outputs per engine step: the table of output variables and `record`."""
