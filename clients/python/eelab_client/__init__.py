"""A client for eelab's REST API (api/openapi.yaml), on the Python standard library only.

    from eelab_client import Client, EelabError
    c = Client("http://127.0.0.1:8080")
    run = c.simulate({"robot": "snake", "gait": {"pattern": "eel"}})
    print(run["result"]["cot"])          # cost of transportation E/(m g d), dimensionless

Units follow the API: SI, angles in degrees (field names carry them: ``energy_j``, ``omega_deg_s``).
"""
from .client import Client, FINAL_RUN_STATUSES, FINAL_SWEEP_STATUSES, RUN_FILTERS
from .errors import EelabError
from .samples import parse_samples_csv, parse_samples_json

__all__ = [
    "Client",
    "EelabError",
    "FINAL_RUN_STATUSES",
    "FINAL_SWEEP_STATUSES",
    "RUN_FILTERS",
    "parse_samples_csv",
    "parse_samples_json",
]
__version__ = "0.1.0"
