"""Analysis: metrics, figures and reports built on results of the other modules."""
