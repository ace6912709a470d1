"""Sphinx configuration of the pacman-lab book (built offline from executed notebooks)."""
project = "pacman-lab"
author = "pacman-lab developers"
copyright = "2026, pacman-lab developers; PaCMan DR 4.2 (2015) by the PaCMan consortium"
# MathJax from the installed package, not a CDN (the module name has dashes).
extensions = ["myst_nb", "sphinx.ext.mathjax", "sphinx-mathjax-offline"]
# Notebooks arrive executed (book/build.py or make test); the book never runs them itself.
nb_execution_mode = "off"
nb_output_stderr = "remove"
# Markdown outputs (our tables) are parsed as MyST, which has tables; commonmark has none.
nb_render_markdown_format = "myst"
myst_enable_extensions = ["dollarmath", "amsmath"]
html_theme = "sphinx_book_theme"
html_title = "pacman-lab: DR 4.2, runnable"
html_static_path = ["_static"]
html_theme_options = {"show_toc_level": 2, "use_download_button": False}
exclude_patterns = ["_build", "**.ipynb_checkpoints"]
suppress_warnings = ["mystnb.unknown_mime_type", "misc.highlighting_failure"]
