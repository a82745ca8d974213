"""Figures, one module per stage; every figure is written as PNG with
:func:`dronego.plots.common.save_figure`."""
