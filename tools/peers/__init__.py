"""crossray's peers: other renderers it is compared with (docs/export.md, "Checking against the
peers"). One module per peer; common.py holds what every comparison shares.

A peer module (povray.py is one) defines:
  NAME           the --peer name ("povray")
  TITLE          how the report names it ("POV-Ray 3.7")
  missing()      None when the peer can run, else the line to print ("<what> not installed
                 (<which script installs it>)")
  render_ids(crossray, scene, width, height, work)
                 the peer's object ids and depths at one sample per pixel centre, as
                 (common.Ids, names): ids and depth per pixel, row by row from the top, the
                 depth tolerance the peer's output allows and its images for the report; and
                 the scene's object names, "background" first (id = position)
and may define render_beauty(crossray, scene, width, height, work) for the lighting checks.
tools/compare-peer and the tests under tests/peers/ find a peer by NAME in PEERS.
"""
from . import povray

PEERS = {povray.NAME: povray}
