# Tennis court: ITF Rules of Tennis, Rule 1 (The Court) and Rule 2 (Permanent Fixtures).
#
# Frame and file format: see fivepoint_sports/courts.py.  Names: left = x < 0 end, right = x > 0
# end, near = y < 0 side (the main camera's side), far = y > 0; a "{x}"/"{y}" in a name is
# declared once for x > 0 / y > 0 and mirrored.
#
# Rule 1: "All court measurements shall be made to the outside of the lines", so each keypoint
# (on the lines' centre-lines) sits half a line width inside the rulebook figure.
name: tennis
description: Tennis court, doubles and singles lines (ITF Rule 1)

parameters:
  # Rule 1: lines other than the baseline, centre service line and centre mark 2.5-5 cm wide.
  line_width: {default: 0.05, min: 0.025, max: 0.05, doc: width of the side and service lines (m)}
  # Rule 1: the baseline may be up to 10 cm wide.  The default is that maximum (common at
  # professional events); it is not a rulebook default.
  baseline_width: {default: 0.10, min: 0.025, max: 0.10, doc: width of the baselines (m)}

derived:
  cw: 0.05                          # Rule 1: centre service line and centre mark 5 cm wide
  bx: 23.77/2 - baseline_width/2    # Rule 1: court 23.77 m long
  dy: 10.97/2 - line_width/2        # Rule 1: doubles court 10.97 m wide
  sy: 8.23/2 - line_width/2         # Rule 1: singles court 8.23 m wide
  # Rule 1: service lines 6.40 m from the net.  UNSURE: taken to the line's outside (baseline-
  # side) edge per Rule 1's "to the outside of the lines"; some sources say the service line is
  # measured to its centre.
  sx: 6.40 - line_width/2
  # Rule 1: centre mark 10 cm long, drawn inside the court from the baseline; its centre-line
  # ends half its width short of the painted end (square cap).
  mark_x: 23.77/2 - baseline_width - 0.10 + cw/2
  post_y: 10.97/2 + 0.914           # Rule 1: net post centres 0.914 m outside the doubles court
  post_z: 1.07                      # Rule 1: cord over the net posts at 1.07 m (posts at most 2.5 cm above it)
  net_z: 0.914                      # Rule 1: net 0.914 m high at the centre
  post_r: 0.075                     # Rule 1: net posts at most 15 cm square or in diameter (the maximum)

# Rules of Tennis, Appendix (recommended court sizes): at least 6.40 m behind the baselines and
# 3.66 m beside the sidelines are clear; the smaller is taken all round.
extent: {length: 23.77, width: 10.97, free_zone: 3.66}

line_colour: [250, 250, 250]
surfaces:                           # typical colours, not rulebook figures
  hard: {playing: [58, 98, 150], surround: [62, 120, 88]}
  clay: {playing: [192, 98, 62], surround: [180, 90, 58]}
  grass: {playing: [96, 142, 66], surround: [86, 128, 60]}

keypoints:                          # Z = 0, at line centre-lines
  "{x}_{y}_doubles_corner": [bx, dy]              # baseline x doubles sideline
  "{x}_{y}_singles_baseline": [bx, sy]            # baseline x singles sideline (T)
  "{x}_{y}_service_line_sideline": [sx, sy]       # service line x singles sideline (T)
  "{x}_service_t": [sx, 0]                        # service line x centre service line (T)
  "{x}_centre_mark": [bx, 0]                      # centre mark x baseline (T)

lines:
  - {name: "{y}_doubles_sideline", kind: segment, width: line_width, from: "left_{y}_doubles_corner", to: "right_{y}_doubles_corner"}
  - {name: "{y}_singles_sideline", kind: segment, width: line_width, from: "left_{y}_singles_baseline", to: "right_{y}_singles_baseline"}
  - {name: "{x}_baseline", kind: segment, width: baseline_width, from: "{x}_near_doubles_corner", to: "{x}_far_doubles_corner"}
  - {name: "{x}_service_line", kind: segment, width: line_width, from: "{x}_near_service_line_sideline", to: "{x}_far_service_line_sideline"}
  - {name: centre_service_line, kind: segment, width: cw, from: left_service_t, to: right_service_t}
  - {name: "{x}_centre_mark", kind: segment, width: cw, from: "{x}_centre_mark", to: [mark_x, 0]}
  # Not modelled: singles sticks (Rule 1: 0.914 m outside the singles court, used with a
  # doubles net in singles matches only).

objects:
  - name: "{y}_net_post"
    kind: net_post
    colour: [34, 72, 48]
    points:
      "{y}_net_post_top": [0, post_y, post_z]     # taken at the cord height
      "{y}_net_post_foot": [0, post_y, 0]
    cylinders:
      - {from: "{y}_net_post_foot", to: "{y}_net_post_top", radius: post_r}
  - name: net
    kind: net
    colour: [236, 236, 236]
    points:
      net_centre_top: [0, 0, net_z]               # Rule 1: held down by the strap at 0.914 m
    quads:                                        # top edge: post top -> centre -> post top
      - {name: "{y}_half", corners: [[0, 0, 0], "{y}_net_post_foot", "{y}_net_post_top", net_centre_top]}
