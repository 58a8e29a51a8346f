"""Seakeeping (issue 13): a hull's hydrodynamic database from Capytaine (database.py), its
radiation state-space fit (fit.py) and the frequency-domain report (frequency.py)."""
