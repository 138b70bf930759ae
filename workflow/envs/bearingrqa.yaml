# Software environment of every rule for `--sdm conda` users: the same pins as environment.txt
# (tests/test_environment.py checks they agree). The library is imported from src/ (PYTHONPATH, common.smk).
channels:
  - conda-forge
dependencies:
  - python=3.11
  - pip
  - pip:
      - snakemake==9.27.1
      - snakemake-executor-plugin-slurm==2.8.0
      - numpy==2.4.6
      - scipy==1.17.1
      - scikit-learn==1.9.1
      - numba==0.68.1
      - xarray==2026.9.0
      - netCDF4==1.7.5.1.post1
      - h5py==3.16.0
      - nptdms==1.13.0
      - pandas==3.1.1
      - matplotlib==3.11.2
      - papermill==2.7.0
      - ipykernel==7.4.0
      - nbconvert==7.17.2
      - jsonschema==4.26.0
      - pyyaml==6.0.3
      - tqdm==4.70.1
      - tabulate==0.10.0
      - SALib==1.6.0
      - multiprocess==0.70.19
      - dill==0.4.1
      - jinja2==3.1.6
      - pytest==9.2.0
      - pytest-xdist==3.8.0
      - ruff==0.17.5
