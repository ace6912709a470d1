"""Pictures: server-less meshcat static HTML (``meshcat_static``) and matplotlib helpers (``plots``)."""
from .meshcat_static import VIEWER_MARKER, StaticScene, share_viewer_script, show_html, viewer_script
from .plots import notebook_figures

__all__ = ["notebook_figures", "StaticScene", "share_viewer_script", "show_html", "viewer_script", "VIEWER_MARKER"]
