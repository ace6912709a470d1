"""Pictures: server-less meshcat static HTML (``meshcat_static``) and matplotlib helpers (``plots``)."""
from .meshcat_static import VIEWER_MARKER, StaticScene, share_viewer_script, show_html, viewer_script

__all__ = ["StaticScene", "share_viewer_script", "show_html", "viewer_script", "VIEWER_MARKER"]
