# Basketball court (FIBA): FIBA Official Basketball Rules, Article 2 (Court) and the FIBA
# Basketball Equipment appendix (backboards, baskets).
#
# Frame and file format: see fivepoint_sports/courts.py.  Names: left = x < 0 end, right = x > 0
# end, near = y < 0 side (the main camera's side), far = y > 0; a "{x}"/"{y}" in a name is
# declared once for x > 0 / y > 0 and mirrored.
#
# Art. 2.2: the court is 28 x 15 m "measured from the inner edge of the boundary line"; Art. 2.4.1:
# the boundary lines are not part of the court.  Other distances are to the edge each article
# names; the keypoints are on the lines' centre-lines.
name: basketball
description: Basketball court (FIBA Official Basketball Rules, Art. 2)

derived:
  lw: 0.05                          # Art. 2.4: all lines 5 cm wide
  ex: 28/2 + lw/2                   # Art. 2.2: 28 m long, to the inner edge of the end lines
  sy: 15/2 + lw/2                   # Art. 2.2: 15 m wide, to the inner edge of the sidelines
  # Art. 2.4.2: the centre line runs from the sidelines' midpoints and extends 0.15 m beyond each
  # sideline (taken beyond its outer edge; centre-line ends half a width short, square caps).
  centre_end: 15/2 + lw + 0.15 - lw/2
  r_centre: 1.80 - lw/2             # Art. 2.4.2: centre circle radius 1.80 m to the outer edge
  # Art. 2.4.3: free-throw line 3.60 m long, its farthest edge 5.80 m from the inner edge of the
  # end line.
  ft_x: 28/2 - 5.80 + lw/2
  ft_y: 3.60/2 - lw/2
  r_ft: 1.80 - lw/2                 # Art. 2.4.2: free-throw semi-circle radius 1.80 m to the outer edge, from the free-throw line's centre
  # Art. 2.4.3: restricted area lines with their outer edges 2.45 m from the mid-point of the end
  # line, ending at the outer edge of the free-throw line (extended).
  lane_y: 2.45 - lw/2
  lane_x: 28/2 - 5.80 + lw/2        # the lane line's centre-line end (square cap reaches 5.80 m)
  # Art. 2.4.4: the point on the floor beneath the centre of the basket is 1.575 m from the
  # inner edge of the end line's mid-point; three-point arc radius 6.75 m to its outer edge;
  # straight lines with their outer edges 0.90 m from the inner edge of the sidelines.
  rim_x: 28/2 - 1.575
  r3: 6.75 - lw/2
  c3_y: 15/2 - 0.90 - lw/2
  x3: rim_x - sqrt(r3*r3 - c3_y*c3_y)
  # Art. 2.4.7: no-charge semi-circle, radius 1.25 m to its inner edge from the point beneath the
  # basket, joined to straight lines 0.375 m long ending 1.20 m from the inner edge of the end line.
  r_nc: 1.25 + lw/2
  nc_end: 28/2 - 1.20 - lw/2
  # FIBA Basketball Equipment: backboard 1.80 m x 1.05 m, lower edge 2.90 m above the floor,
  # front face 1.20 m from the inner edge of the end line; ring top 3.05 m above the floor,
  # inner diameter 0.450 m (at most 0.459 m).
  board_x: 28/2 - 1.20
  board_y: 1.80/2
  board_bottom: 2.90
  board_top: 2.90 + 1.05
  rim_z: 3.05
  rim_r: 0.45/2

# UNSURE: FIBA Basketball Equipment asks for a clear area of at least 2 m around the court (the
# team benches and the scorer's table stand beyond it); taken as the free zone.
extent: {length: 28, width: 15, free_zone: 2}

line_colour: [250, 250, 250]        # Art. 2.4: lines of the same (preferably white) colour
surfaces:                           # typical colours, not rulebook figures
  maple: {playing: [212, 172, 122], surround: [150, 92, 60]}
  blue: {playing: [52, 96, 156], surround: [34, 62, 110]}

keypoints:                          # Z = 0, at line centre-lines
  "{x}_{y}_corner": [ex, sy]                          # end line x sideline
  "{y}_centre_line_sideline": [0, sy]                 # centre line x sideline (it extends 0.15 m beyond)
  "{y}_centre_circle_centre_line": [0, r_centre]      # centre circle x centre line
  "{x}_{y}_lane_endline": [ex, lane_y]                # restricted area line x end line (T)
  # The restricted area's front corners: the free-throw line (3.60 m) does not reach them, so
  # they are line ends (Art. 2.4.3: "free-throw lines (extended)").
  "{x}_{y}_lane_corner": {x: lane_x, y: lane_y, kind: end}
  "{x}_{y}_free_throw_line_end": [ft_x, ft_y]         # free-throw line x semi-circle
  "{x}_{y}_three_point_endline": [ex, c3_y]           # three-point line x end line (T)
  "{x}_{y}_three_point_arc_end": [x3, c3_y]           # three-point straight line x arc

lines:
  - {name: "{y}_sideline", kind: segment, width: lw, from: "left_{y}_corner", to: "right_{y}_corner"}
  - {name: "{x}_end_line", kind: segment, width: lw, from: "{x}_near_corner", to: "{x}_far_corner"}
  - {name: centre_line, kind: segment, width: lw, from: [0, -centre_end], to: [0, centre_end]}
  - {name: centre_circle, kind: circle, width: lw, centre: [0, 0], radius: r_centre}
  - {name: "{x}_{y}_lane_line", kind: segment, width: lw, from: "{x}_{y}_lane_endline", to: "{x}_{y}_lane_corner"}
  - {name: "{x}_free_throw_line", kind: segment, width: lw, from: "{x}_near_free_throw_line_end", to: "{x}_far_free_throw_line_end"}
  # UNSURE: older rules drew the semi-circle's half inside the restricted area as a broken
  # line; not modelled.
  - {name: "{x}_free_throw_circle", kind: arc, width: lw, centre: [ft_x, 0], radius: r_ft, from: "{x}_far_free_throw_line_end", to: "{x}_near_free_throw_line_end"}
  - {name: "{x}_{y}_three_point_line", kind: segment, width: lw, from: "{x}_{y}_three_point_endline", to: "{x}_{y}_three_point_arc_end"}
  - {name: "{x}_three_point_arc", kind: arc, width: lw, centre: [rim_x, 0], radius: r3, from: "{x}_far_three_point_arc_end", to: "{x}_near_three_point_arc_end"}
  - {name: "{x}_no_charge_arc", kind: arc, width: lw, centre: [rim_x, 0], radius: r_nc, from: [rim_x, r_nc], to: [rim_x, -r_nc]}
  - {name: "{x}_{y}_no_charge_line", kind: segment, width: lw, from: [rim_x, r_nc], to: [nc_end, r_nc]}
  # Not modelled: the free-throw rebound place marks along the restricted area (Art. 2.4.3; we
  # are not sure of their current spacing) and the throw-in lines and team bench lines
  # (Art. 2.4.5-2.4.6), which sit on one side only.

objects:
  - name: "{x}_backboard"
    kind: backboard
    colour: [196, 214, 226]
    points:                         # corners of the front face
      "{x}_{y}_backboard_bottom": [board_x, board_y, board_bottom]
      "{x}_{y}_backboard_top": [board_x, board_y, board_top]
    quads:
      - {corners: ["{x}_near_backboard_bottom", "{x}_far_backboard_bottom", "{x}_far_backboard_top", "{x}_near_backboard_top"]}
  - name: "{x}_rim"
    kind: rim
    colour: [232, 92, 30]
    points:
      "{x}_rim_centre": [rim_x, 0, rim_z]           # centre of the ring, at the height of its top
    rings:
      - {centre: "{x}_rim_centre", radius: rim_r}
