"""granshear_analysis: yield loci of FT4 shear tests and of simulated shear, and the
comparison between them.  Pure Python (numpy, scipy, pandas, matplotlib); never imports YADE.
"""
__version__ = "0.1.0"
