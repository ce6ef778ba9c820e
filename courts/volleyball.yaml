# Indoor volleyball court: FIVB Official Volleyball Rules, Rule 1 (Playing area) and Rule 2
# (Net and posts).
#
# Frame and file format: see fivepoint_sports/courts.py.  Names: left = x < 0 end, right = x > 0
# end, near = y < 0 side (the main camera's side), far = y > 0; a "{x}"/"{y}" in a name is
# declared once for x > 0 / y > 0 and mirrored.
name: volleyball
description: Indoor volleyball court (FIVB Rules 1 and 2)

parameters:
  # Rule 2.1: net height 2.43 m for men, 2.24 m for women (measured at the centre of the court;
  # over the side lines it may be at most 2 cm higher).  The range admits youth heights.
  net_height: {default: 2.43, min: 2.0, max: 2.5, doc: height of the top of the net (m)}
  # Rule 2.5.1: posts 0.50-1.00 m outside the side lines.  UNSURE: we take the distance from the
  # side line's outer edge, and 1 m as the default (as we recall, the figure for FIVB World and
  # Official competitions).
  post_offset: {default: 1.0, min: 0.5, max: 1.0, doc: distance of the posts outside the side lines (m)}

derived:
  lw: 0.05                          # Rule 1.3.1: all lines 5 cm wide
  ex: 9 - lw/2                      # Rule 1.1: court 18 x 9 m; Rule 1.3.2: boundary lines drawn inside those dimensions
  sy: 4.5 - lw/2
  ax: 3 - lw/2                      # Rule 1.3.4: attack line's rear edge 3 m from the axis of the centre line
  # Rule 1.3.4: for FIVB, World and Official competitions the attack line is extended outside
  # the side lines by 5 dashes 15 cm long, 5 cm wide, 20 cm apart, 1.75 m in all.  UNSURE: 1.75 m
  # only adds up with a 20 cm gap before each dash, so the first dash starts 20 cm from the side
  # line's outer edge.  d1..d5: the dashes' centre-line starts (each is 15 - 5 = 10 cm long
  # between its square caps).
  d1: 4.5 + 0.20 + lw/2
  d2: d1 + 0.35
  d3: d2 + 0.35
  d4: d3 + 0.35
  d5: d4 + 0.35
  dash: 0.15 - lw
  # Rule 1.4.1: the service zone is limited by two short lines, 15 cm long, 20 cm behind the end
  # line, as extensions of the side lines.
  zone_x0: 9 + 0.20 + lw/2
  zone_x1: 9 + 0.35 - lw/2
  net_bottom: net_height - 1.0      # Rule 2.2: the net is 1 m wide (vertically)
  net_half: 9.5 / 2                 # Rule 2.2: the net is 9.50-10 m long (the minimum)
  band_in: 4.5 - 0.05               # Rule 2.3: side bands 5 cm wide, 1 m long, directly above each side line
  ant_y: 4.5 + 0.005                # Rule 2.4: antennae (10 mm diameter) at the outer edge of each side band
  ant_top: net_height + 0.80        # Rule 2.4: the top 80 cm of the 1.80 m antenna extends above the net
  ant_bottom: ant_top - 1.80
  post_y: 4.5 + post_offset
  post_z: 2.55                      # Rule 2.5.1: posts 2.55 m high
  post_r: 0.05                      # not a rulebook figure (drawing only)

# Rule 1.1: the free zone is at least 3 m wide on all sides (FIVB world competitions: 5 m
# from the side lines, 6.5 m from the end lines); no camera stands in it during play.
extent: {length: 18, width: 9, free_zone: 3}

line_colour: [250, 250, 250]
surfaces:                           # typical colours, not rulebook figures
  orange_blue: {playing: [214, 112, 58], surround: [38, 104, 160]}
  blue_green: {playing: [44, 98, 168], surround: [60, 142, 96]}
  wood: {playing: [206, 166, 116], surround: [206, 166, 116]}

keypoints:                          # Z = 0, at line centre-lines
  "{x}_{y}_corner": [ex, sy]                      # end line x side line
  "{y}_centre_line_end": [0, sy]                  # centre line x side line (T)
  "{x}_{y}_attack_line_end": [ax, sy]             # attack line x side line (T)

lines:
  - {name: "{y}_side_line", kind: segment, width: lw, from: "left_{y}_corner", to: "right_{y}_corner"}
  - {name: "{x}_end_line", kind: segment, width: lw, from: "{x}_near_corner", to: "{x}_far_corner"}
  # Rule 1.3.3: the axis of the centre line divides the court into two 9 x 9 m halves
  - {name: centre_line, kind: segment, width: lw, from: near_centre_line_end, to: far_centre_line_end}
  - {name: "{x}_attack_line", kind: segment, width: lw, from: "{x}_near_attack_line_end", to: "{x}_far_attack_line_end"}
  - {name: "{x}_{y}_attack_dash_1", kind: segment, width: lw, from: [ax, d1], to: [ax, d1 + dash]}
  - {name: "{x}_{y}_attack_dash_2", kind: segment, width: lw, from: [ax, d2], to: [ax, d2 + dash]}
  - {name: "{x}_{y}_attack_dash_3", kind: segment, width: lw, from: [ax, d3], to: [ax, d3 + dash]}
  - {name: "{x}_{y}_attack_dash_4", kind: segment, width: lw, from: [ax, d4], to: [ax, d4 + dash]}
  - {name: "{x}_{y}_attack_dash_5", kind: segment, width: lw, from: [ax, d5], to: [ax, d5 + dash]}
  - {name: "{x}_{y}_service_zone_mark", kind: segment, width: lw, from: [zone_x0, sy], to: [zone_x1, sy]}
  # Not modelled: the coaches' restriction line (Rule 1.3.5), on the team-bench side only.

objects:
  - name: net
    kind: net
    colour: [28, 28, 28]
    points:
      "{y}_net_top_sideline": [0, sy, net_height]     # top of the net above the side line
      "{y}_net_bottom_sideline": [0, sy, net_bottom]  # bottom of the side band
    quads:
      - {name: mesh, corners: [[0, -net_half, net_bottom], [0, net_half, net_bottom], [0, net_half, net_height], [0, -net_half, net_height]]}
  - name: "{y}_side_band"
    kind: net
    colour: [245, 245, 245]
    quads:
      - {corners: [[0, band_in, net_bottom], [0, 4.5, net_bottom], [0, 4.5, net_height], [0, band_in, net_height]]}
  - name: "{y}_antenna"
    kind: antenna
    colour: [220, 40, 40]           # Rule 2.4: top 80 cm striped in contrasting colours, preferably red and white
    points:
      "{y}_antenna_tip": [0, ant_y, ant_top]
      "{y}_antenna_base": [0, ant_y, ant_bottom]
    cylinders:
      - {from: "{y}_antenna_base", to: "{y}_antenna_tip", radius: 0.005}
  - name: "{y}_net_post"
    kind: net_post
    colour: [150, 150, 156]
    points:
      "{y}_net_post_top": [0, post_y, post_z]
      "{y}_net_post_foot": [0, post_y, 0]
    cylinders:
      - {from: "{y}_net_post_foot", to: "{y}_net_post_top", radius: post_r}
