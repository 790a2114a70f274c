"""What leaves the process: Rerun recordings and blueprints (`recording`), matplotlib figures
of any run (`plotting`), the atomic write both use (`atomic`) and a batch's rows as a
Parquet dataset (`study_file`). Knows results, not the
solver; imported on demand (``from hydrolink.output import recording``), not by
``import hydrolink``."""
