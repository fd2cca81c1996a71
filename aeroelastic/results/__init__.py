"""Results: labelled Datasets of the solutions and their netCDF files (labels only, no physics).

``variables`` (the one registry of variable name → dims, units, long_name), ``solution`` (the
Dataset of a trimmed solution), ``netcdf_io`` (atomic netCDF files), ``glossary`` (the
generated page of every dataset variable).
"""
