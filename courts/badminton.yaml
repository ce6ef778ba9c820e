# Badminton court: BWF Laws of Badminton, Law 1 (Court and court equipment) and its diagram.
#
# Frame and file format: see fivepoint_sports/courts.py.  Names: left = x < 0 end, right = x > 0
# end, near = y < 0 side (the main camera's side), far = y > 0; a "{x}"/"{y}" in a name is
# declared once for x > 0 / y > 0 and mirrored.
#
# Law 1: "All lines form part of the area which they define", so every distance in the diagram
# is taken to the outer edge of the line bounding the area (for a service court, the edge away
# from it), and the keypoints (on the lines' centre-lines) sit half a line width inside.
# Subsection numbers are not cited: we are not sure of their numbering across editions.
name: badminton
description: Badminton court, doubles and singles lines (BWF Law 1)

derived:
  lw: 0.04                          # Law 1: lines 40 mm wide
  bx: 13.40/2 - lw/2                # Law 1 diagram: court 13.40 m long
  dy: 6.10/2 - lw/2                 # Law 1 diagram: doubles width 6.10 m
  sy: 5.18/2 - lw/2                 # Law 1 diagram: singles width 5.18 m
  ssx: 1.98 + lw/2                  # Law 1 diagram: short service line 1.98 m from the net (to its net-side edge)
  # Law 1 diagram: doubles long service line 0.76 m inside the back boundary line, taken to its
  # back edge; that leaves 0.72 m clear between the two lines, the figure other sources quote.
  lsx: 13.40/2 - 0.76 - lw/2
  post_z: 1.55                      # Law 1: posts 1.55 m high
  net_z: 1.524                      # Law 1: top of the net 1.524 m at the centre of the court ...
  net_side_z: 1.55                  # ... and 1.55 m over the side lines for doubles
  net_depth: 0.76                   # Law 1: the net is 760 mm deep
  # Law 1: the posts are placed on the doubles side lines.  UNSURE: we put their axes on the
  # side lines' centre-line; post thickness is not a rulebook figure (drawing only).
  post_r: 0.02

# UNSURE: the Laws set no clear area; BWF hall guidance asks for about 2 m around a court.
extent: {length: 13.40, width: 6.10, free_zone: 2}

line_colour: [250, 250, 250]        # Law 1: white or yellow
surfaces:                           # typical colours, not rulebook figures
  green_mat: {playing: [44, 124, 88], surround: [46, 70, 128]}
  wood: {playing: [206, 166, 116], surround: [206, 166, 116]}

keypoints:                          # Z = 0, at line centre-lines
  "{x}_{y}_corner": [bx, dy]                      # back boundary line x doubles side line
  "{x}_{y}_singles_back": [bx, sy]                # back boundary line x singles side line (T)
  "{x}_{y}_long_service_doubles": [lsx, dy]       # doubles long service line x doubles side line (T)
  "{x}_{y}_long_service_singles": [lsx, sy]       # doubles long service line x singles side line
  "{x}_{y}_short_service_doubles": [ssx, dy]      # short service line x doubles side line (T)
  "{x}_{y}_short_service_singles": [ssx, sy]      # short service line x singles side line
  "{x}_short_service_centre": [ssx, 0]            # short service line x centre line (T)
  "{x}_long_service_centre": [lsx, 0]             # doubles long service line x centre line
  "{x}_back_centre": [bx, 0]                      # back boundary line x centre line (T)

lines:
  - {name: "{y}_doubles_side_line", kind: segment, width: lw, from: "left_{y}_corner", to: "right_{y}_corner"}
  - {name: "{y}_singles_side_line", kind: segment, width: lw, from: "left_{y}_singles_back", to: "right_{y}_singles_back"}
  - {name: "{x}_back_boundary_line", kind: segment, width: lw, from: "{x}_near_corner", to: "{x}_far_corner"}
  - {name: "{x}_long_service_line", kind: segment, width: lw, from: "{x}_near_long_service_doubles", to: "{x}_far_long_service_doubles"}
  - {name: "{x}_short_service_line", kind: segment, width: lw, from: "{x}_near_short_service_doubles", to: "{x}_far_short_service_doubles"}
  # Law 1 diagram: the centre line runs from the short service line to the back boundary line
  - {name: "{x}_centre_line", kind: segment, width: lw, from: "{x}_short_service_centre", to: "{x}_back_centre"}

objects:
  - name: "{y}_net_post"
    kind: net_post
    colour: [40, 40, 44]
    points:
      "{y}_net_post_top": [0, dy, post_z]
      "{y}_net_post_foot": [0, dy, 0]
    cylinders:
      - {from: "{y}_net_post_foot", to: "{y}_net_post_top", radius: post_r}
  - name: net
    kind: net
    colour: [30, 30, 30]
    points:
      net_centre_top: [0, 0, net_z]
      "{y}_net_top_sideline": [0, dy, net_side_z]   # the same place as the post top (posts on the side lines)
    quads:
      - {name: "{y}_half", corners: [[0, 0, net_z - net_depth], [0, dy, net_side_z - net_depth], "{y}_net_top_sideline", net_centre_top]}
