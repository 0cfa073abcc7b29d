"""crossray's peers: other renderers it is compared with (docs/export.md, "Checking against the
peers"). One module per peer; common.py holds what every comparison shares.

A peer module (povray.py and mitsuba.py are) runs under any python3 and defines:
  NAME           the --peer name ("povray")
  TITLE          how the report names it ("POV-Ray")
  missing()      None when the peer can run, else the line to print ("<what> not installed
                 (<which script installs it>)")
  render_ids(crossray, scene, width, height, work, shown=False)
                 the peer's object ids and depths at one sample per pixel centre, as
                 (common.Ids, names): ids and depth per pixel, row by row from the top, the
                 depth tolerance the peer's output allows and (with `shown`) its images for
                 the report; and the scene's object names, "background" first (id = position)
and may define render_beauty(crossray, scene, width, height, work), the peer's image of the
scene as a linear EXR for the report.
tools/compare-peer finds a peer by NAME in PEERS; the tests under tests/peers/ import theirs.
"""
from . import mitsuba, povray

PEERS = {peer.NAME: peer for peer in (povray, mitsuba)}
