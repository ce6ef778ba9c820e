# Basketball court (NBA): Official Rules of the National Basketball Association, Rule No. 1
# (Court Dimensions - Equipment) and its court diagram.  Figures are in feet and inches,
# converted exactly (1 ft = 0.3048 m).
#
# Frame and file format: see fivepoint_sports/courts.py.  Names: left = x < 0 end, right = x > 0
# end, near = y < 0 side (the main camera's side), far = y > 0; a "{x}"/"{y}" in a name is
# declared once for x > 0 / y > 0 and mirrored.
#
# UNSURE: which edge of a line several NBA distances are measured to.  We take the court's 94 x
# 50 ft to the inner edges of the boundary lines (as FIBA and NCAA do), the lane's 16 ft to its
# lines' outer edges (Rule 1: "all boundary lines are part of the lane"), circle radii to their
# outer edges, and the restricted-area radius to its inner edge.  Each is at most 1 in off.
name: basketball_nba
description: Basketball court (NBA Rule No. 1), 94 x 50 ft

derived:
  ft: 0.3048
  inch: 0.0254
  lw: 2*inch                        # Rule 1: lines 2 in wide
  ex: 47*ft + lw/2                  # Rule 1: court 94 ft long
  sy: 25*ft + lw/2                  # Rule 1: court 50 ft wide
  r_centre: 6*ft - lw/2             # Rule 1 diagram: centre circle radius 6 ft
  r_inner: 2*ft - lw/2              # Rule 1 diagram: inner centre circle radius 2 ft
  board_x: 47*ft - 4*ft             # Rule 1: backboard face 4 ft inside the baseline
  # Rule 1: free-throw line 15 ft from the plane of the backboard face (to its far edge: 19 ft
  # from the baseline); lane 16 ft wide.
  ft_x: board_x - 15*ft + lw/2
  lane_y: 8*ft - lw/2
  r_ft: 6*ft - lw/2                 # Rule 1 diagram: free-throw circle radius 6 ft
  # Rule 1: ring 18 in inside diameter, its nearest inside edge 6 in from the backboard face.
  rim_x: board_x - 6*inch - 9*inch
  # Rule 1: three-point line: straight lines 3 ft from the sidelines (22 ft from the basket's
  # centre) and an arc of 23 ft 9 in from the middle of the basket, both to the outer edge.
  c3_y: 22*ft - lw/2
  r3: 23.75*ft - lw/2
  x3: rim_x - sqrt(r3*r3 - c3_y*c3_y)
  # Rule 1: restricted area, a 4 ft radius half circle from the centre of the basket joined to
  # the backboard's plane by straight lines.
  r_ra: 4*ft + lw/2
  ra_end: board_x - lw/2
  # Rule 1: backboard 6 ft wide, 3 1/2 ft high; ring top 10 ft above the floor.
  board_y: 3*ft
  # UNSURE: the NBA text we know gives no height for the backboard's lower edge; taken as 6 in
  # below the ring (9 ft 6 in), which is FIBA's 2.90 m vs 3.05 m.
  board_bottom: 9.5*ft
  board_top: board_bottom + 3.5*ft
  rim_z: 10*ft
  rim_r: 9*inch

# UNSURE: NBA Rule 1 asks for at least 3 ft (preferably 10 ft) of unobstructed space outside the
# boundary lines; the 3 ft are taken as the free zone.
extent: {length: 94*ft, width: 50*ft, free_zone: 3*ft}

line_colour: [250, 250, 250]
surfaces:                           # typical colours, not rulebook figures
  maple: {playing: [214, 174, 124], surround: [120, 62, 40]}

keypoints:                          # Z = 0, at line centre-lines
  "{x}_{y}_corner": [ex, sy]                          # baseline x sideline
  "{y}_centre_line_sideline": [0, sy]                 # division line x sideline (T)
  "{y}_centre_circle_centre_line": [0, r_centre]      # centre circle x division line
  "{y}_inner_circle_centre_line": [0, r_inner]        # inner circle x division line
  "{x}_{y}_lane_endline": [ex, lane_y]                # lane line x baseline (T)
  "{x}_{y}_lane_corner": [ft_x, lane_y]               # lane line x free-throw line
  "{x}_{y}_free_throw_circle": [ft_x, r_ft]           # free-throw circle x free-throw line (T)
  "{x}_{y}_three_point_endline": [ex, c3_y]           # three-point line x baseline (T)
  "{x}_{y}_three_point_arc_end": [x3, c3_y]           # three-point straight line x arc

lines:
  - {name: "{y}_sideline", kind: segment, width: lw, from: "left_{y}_corner", to: "right_{y}_corner"}
  - {name: "{x}_baseline", kind: segment, width: lw, from: "{x}_near_corner", to: "{x}_far_corner"}
  - {name: centre_line, kind: segment, width: lw, from: near_centre_line_sideline, to: far_centre_line_sideline}
  - {name: centre_circle, kind: circle, width: lw, centre: [0, 0], radius: r_centre}
  - {name: inner_circle, kind: circle, width: lw, centre: [0, 0], radius: r_inner}
  - {name: "{x}_{y}_lane_line", kind: segment, width: lw, from: "{x}_{y}_lane_endline", to: "{x}_{y}_lane_corner"}
  - {name: "{x}_free_throw_line", kind: segment, width: lw, from: "{x}_near_lane_corner", to: "{x}_far_lane_corner"}
  # the circle's half outside the lane; the broken half inside the lane is not modelled
  - {name: "{x}_free_throw_circle", kind: arc, width: lw, centre: [ft_x, 0], radius: r_ft, from: "{x}_far_free_throw_circle", to: "{x}_near_free_throw_circle"}
  - {name: "{x}_{y}_three_point_line", kind: segment, width: lw, from: "{x}_{y}_three_point_endline", to: "{x}_{y}_three_point_arc_end"}
  - {name: "{x}_three_point_arc", kind: arc, width: lw, centre: [rim_x, 0], radius: r3, from: "{x}_far_three_point_arc_end", to: "{x}_near_three_point_arc_end"}
  - {name: "{x}_restricted_area_arc", kind: arc, width: lw, centre: [rim_x, 0], radius: r_ra, from: [rim_x, r_ra], to: [rim_x, -r_ra]}
  - {name: "{x}_{y}_restricted_area_line", kind: segment, width: lw, from: [rim_x, r_ra], to: [ra_end, r_ra]}
  # Not modelled (we are not sure of their exact positions): the hash marks on the sidelines and
  # baselines, the lane space marks and blocks, and the coaching boxes.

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
