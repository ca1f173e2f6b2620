"""Files: provenance (git revision, fingerprints, the CF/ACDD attribute block), atomic
writes, NetCDF, the layout of every dataset hipdyn writes, the tables and the dataset
archive.  Nothing here computes a result: the values come from :mod:`hipdyn.runs` (which
runs the engines and :mod:`hipdyn.analysis`); io lays them out, writes and reads them.

* :mod:`.provenance` -- :func:`~.provenance.git_revision`, :func:`~.provenance.sha256`,
  :func:`~.provenance.global_attributes`;
* :mod:`.atomic`, :mod:`.netcdf` -- writes that complete or leave the previous file;
* :mod:`.case_dataset` -- the variables and attributes of a case's dataset;
* :mod:`.cases` -- :func:`~.cases.open_cases`, several case datasets along ``case``;
* :mod:`.chunks` -- a study's item summaries and chunk files, and their fingerprints;
* :mod:`.study_dataset`, :mod:`.wear_study_dataset` -- the attributes of a study's gathered dataset;
* :mod:`.spatial_dataset` -- a spatial trajectory and its wear map;
* :mod:`.worn_cup_dataset` -- a cup that wears, and the fingerprint of its configuration;
* :mod:`.inputs` -- the walking-cycle inputs file;
* :mod:`.tables` -- Tables 1 and 2 as CSV and NetCDF;
* :mod:`.archive` -- the zip of every dataset; :mod:`.unpack` -- its checked restore.
"""
