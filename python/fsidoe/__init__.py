"""A client of fsidoe's REST API (`fsidoe serve`) for scripts and notebooks.

    from fsidoe import Client
    client = Client("http://127.0.0.1:8080", token="...")   # the token: `fsidoe token --db STORE`
    frame = client.points("plunging-airfoil", as_frame=True)
"""

from fsidoe.client import Client, Prediction
from fsidoe.errors import FsidoeError
from fsidoe.events import Event

__all__ = ["Client", "Event", "FsidoeError", "Prediction"]
__version__ = "0.1.0"
