# Furniture priors for the procedural house generator (sonar::sim::HouseGenerator).
#
# This file is data: the generator embeds it at build time and `--priors FILE` overrides it.
# It states, explicitly, what a learner (the TPM) can pick up from our houses:
#   P(kind | room type)  -> `rooms.<type>.objects.<kind>.p`  (probability the room gets it)
#   how many             -> `count: [min, max]`, drawn uniformly
#   exclusions           -> `unless: [kinds]`: skipped if the room already has one of them
#   where in the room    -> the kind's `place` (see below)
# docs/house-generator.md derives P(category | room type) from it.
#
# Units: metres. Object frame: x forward (the side that faces the room), y left, z up.
# size_m: [[depth_min, depth_max], [width_min, width_max], [height_min, height_max]].
#
# Placement modes:
#   wall     back against a wall, facing into the room
#   corner   against a wall, pushed into a corner
#   free     free-standing, aligned with the room, clearance_m from walls and other furniture
#   hung     on a wall at centre height height_m (pictures, towels, wall TVs, wall cabinets)
#   on       on the top surface of one of the `parent` kinds in the same room
#   around   around a `parent` table (chairs), facing it
#   front    in front of a `parent` (desk chair, bar stools), facing it
#   beside   next to a `parent` against the same wall (nightstands by the bed)
# A kind with `parent` is skipped when no parent was placed in the room.

format_version: 1

program:
  # Rooms every house has, then extra rooms drawn by weight up to the room count.
  always: [living_room, kitchen, bathroom, bedroom]
  hallway_from_rooms: 6          # houses with at least this many rooms get a corridor
  extra_weights: {bedroom: 3.0, bathroom: 1.6, dining_room: 2.0, office: 1.4, laundry: 1.1,
                  closet: 1.6, gym: 1.2}
  extra_caps: {dining_room: 1, laundry: 1, gym: 1, office: 2, bedroom: 5, bathroom: 4, closet: 3}
  corridor_width_m: [1.2, 1.6]
  band_depth_m: [3.0, 4.4]
  wall_height_m: [2.5, 3.0]
  exterior_wall_thickness_m: 0.2
  interior_wall_thickness_m: 0.1
  door_width_m: [0.8, 1.0]
  door_height_m: 2.05
  floor_area_m2: [40, 300]

room_types:
  living_room: {area_m2: [16, 30], min_side_m: 3.2}
  kitchen:     {area_m2: [8, 15],  min_side_m: 2.4}
  dining_room: {area_m2: [9, 15],  min_side_m: 2.8}
  bedroom:     {area_m2: [9, 17],  min_side_m: 2.6}
  bathroom:    {area_m2: [4, 7.5], min_side_m: 1.7}
  office:      {area_m2: [7, 11],  min_side_m: 2.4}
  laundry:     {area_m2: [3.5, 6], min_side_m: 1.6}
  closet:      {area_m2: [2.2, 4], min_side_m: 1.3}
  gym:         {area_m2: [9, 15],  min_side_m: 2.8}
  hallway:     {area_m2: [0, 0],   min_side_m: 1.2}   # sized by the corridor

kinds:
  # --- goal categories -----------------------------------------------------------------
  dining_chair:     {category: chair, shape: chair, size_m: [[0.45, 0.52], [0.42, 0.48], [0.82, 0.98]], place: around, parent: [dining_table, kitchen_table], color: [120, 82, 50]}
  desk_chair:       {category: chair, shape: chair, size_m: [[0.5, 0.58], [0.5, 0.58], [0.85, 1.05]], place: front, parent: [desk], color: [40, 40, 45]}
  side_chair:       {category: chair, shape: chair, size_m: [[0.45, 0.52], [0.42, 0.48], [0.82, 0.95]], place: corner, color: [150, 110, 70]}
  dining_table:     {category: table, shape: table, size_m: [[0.8, 1.0], [1.2, 1.8], [0.72, 0.77]], place: free, clearance_m: 0.8, color: [140, 95, 55]}
  kitchen_table:    {category: table, shape: table, size_m: [[0.7, 0.8], [0.8, 1.2], [0.72, 0.77]], place: free, clearance_m: 0.75, color: [190, 160, 120]}
  coffee_table:     {category: table, shape: table, size_m: [[0.5, 0.7], [0.9, 1.3], [0.4, 0.48]], place: free, clearance_m: 0.6, color: [110, 75, 45]}
  side_table:       {category: table, shape: table, size_m: [[0.4, 0.5], [0.4, 0.5], [0.5, 0.62]], place: corner, color: [125, 90, 60]}
  console_table:    {category: table, shape: table, size_m: [[0.3, 0.35], [0.8, 1.2], [0.75, 0.85]], place: wall, color: [100, 70, 45]}
  picture:          {category: picture, shape: box, size_m: [[0.03, 0.04], [0.4, 1.0], [0.3, 0.8]], place: hung, height_m: [1.35, 1.7], color: [200, 170, 90]}
  tv_stand:         {category: cabinet, shape: box, size_m: [[0.4, 0.5], [1.2, 1.8], [0.45, 0.6]], place: wall, color: [60, 55, 50]}
  sideboard:        {category: cabinet, shape: box, size_m: [[0.42, 0.5], [1.2, 1.8], [0.8, 0.9]], place: wall, color: [130, 90, 55]}
  tall_cabinet:     {category: cabinet, shape: box, size_m: [[0.55, 0.6], [0.6, 0.9], [1.9, 2.1]], place: corner, color: [225, 220, 205]}
  wall_cabinet:     {category: cabinet, shape: box, size_m: [[0.33, 0.36], [0.6, 1.2], [0.6, 0.72]], place: hung, height_m: [1.8, 1.85], color: [225, 220, 205]}
  bathroom_cabinet: {category: cabinet, shape: box, size_m: [[0.15, 0.2], [0.4, 0.7], [0.5, 0.7]], place: hung, height_m: [1.5, 1.65], color: [235, 235, 235]}
  storage_cabinet:  {category: cabinet, shape: box, size_m: [[0.4, 0.5], [0.6, 1.0], [0.8, 1.2]], place: wall, color: [150, 150, 155]}
  sofa_cushion:     {category: cushion, shape: box, size_m: [[0.12, 0.16], [0.38, 0.46], [0.36, 0.44]], place: on, parent: [sofa, armchair], color: [200, 80, 70]}
  pillow:           {category: cushion, shape: box, size_m: [[0.35, 0.45], [0.55, 0.7], [0.1, 0.14]], place: on, parent: [bed], color: [240, 240, 235]}
  sofa:             {category: sofa, shape: sofa, size_m: [[0.85, 1.0], [1.6, 2.4], [0.8, 0.92]], place: wall, color: [70, 90, 130]}
  bed:              {category: bed, shape: bed, size_m: [[1.95, 2.1], [0.95, 1.8], [0.9, 1.15]], place: wall, color: [170, 150, 130]}
  dresser:          {category: chest_of_drawers, shape: box, size_m: [[0.42, 0.5], [0.8, 1.3], [0.75, 1.05]], place: wall, color: [150, 105, 65]}
  nightstand:       {category: chest_of_drawers, shape: box, size_m: [[0.38, 0.45], [0.4, 0.5], [0.5, 0.62]], place: beside, parent: [bed], color: [150, 105, 65]}
  hall_chest:       {category: chest_of_drawers, shape: box, size_m: [[0.3, 0.35], [0.7, 1.0], [0.8, 0.95]], place: wall, color: [120, 85, 55]}
  floor_plant:      {category: plant, shape: plant, size_m: [[0.35, 0.55], [0.35, 0.55], [0.6, 1.6]], place: corner, color: [60, 140, 60]}
  table_plant:      {category: plant, shape: plant, size_m: [[0.16, 0.25], [0.16, 0.25], [0.22, 0.4]], place: on, parent: [dining_table, kitchen_table, coffee_table, side_table, console_table, sideboard, dresser, desk, kitchen_counter, hall_chest], color: [70, 150, 70]}
  bathroom_sink:    {category: sink, shape: pedestal_sink, size_m: [[0.45, 0.52], [0.5, 0.6], [0.85, 0.9]], place: wall, color: [245, 245, 245]}
  utility_sink:     {category: sink, shape: pedestal_sink, size_m: [[0.5, 0.6], [0.55, 0.7], [0.88, 0.92]], place: wall, color: [215, 215, 220]}
  kitchen_sink:     {category: sink, shape: box, size_m: [[0.42, 0.48], [0.55, 0.8], [0.05, 0.07]], place: on, parent: [kitchen_counter], color: [190, 195, 200]}
  vanity_sink:      {category: sink, shape: box, size_m: [[0.38, 0.42], [0.45, 0.55], [0.05, 0.07]], place: on, parent: [vanity], color: [245, 245, 245]}
  toilet:           {category: toilet, shape: toilet, size_m: [[0.65, 0.75], [0.38, 0.45], [0.75, 0.85]], place: wall, color: [250, 250, 250]}
  bar_stool:        {category: stool, shape: stool, size_m: [[0.36, 0.42], [0.36, 0.42], [0.62, 0.76]], place: front, parent: [kitchen_counter], color: [90, 60, 40]}
  footstool:        {category: stool, shape: stool, size_m: [[0.38, 0.48], [0.38, 0.48], [0.4, 0.48]], place: free, clearance_m: 0.6, color: [140, 60, 60]}
  towel:            {category: towel, shape: box, size_m: [[0.04, 0.06], [0.35, 0.65], [0.5, 0.8]], place: hung, height_m: [1.0, 1.25], color: [90, 160, 200]}
  wall_tv:          {category: tv_monitor, shape: box, size_m: [[0.06, 0.1], [0.9, 1.4], [0.55, 0.8]], place: hung, height_m: [1.15, 1.4], color: [20, 20, 25]}
  stand_tv:         {category: tv_monitor, shape: tv, size_m: [[0.2, 0.25], [0.8, 1.2], [0.5, 0.75]], place: on, parent: [tv_stand, dresser, sideboard], color: [20, 20, 25]}
  computer_monitor: {category: tv_monitor, shape: tv, size_m: [[0.16, 0.2], [0.5, 0.7], [0.36, 0.46]], place: on, parent: [desk], color: [25, 25, 30]}
  shower:           {category: shower, shape: shower, size_m: [[0.85, 1.0], [0.85, 1.0], [2.0, 2.1]], place: corner, color: [200, 225, 235]}
  bathtub:          {category: bathtub, shape: bathtub, size_m: [[0.7, 0.8], [1.5, 1.75], [0.5, 0.6]], place: corner, color: [245, 245, 250]}
  kitchen_counter:  {category: counter, shape: box, size_m: [[0.6, 0.65], [1.2, 2.6], [0.88, 0.92]], place: wall, color: [180, 175, 165]}
  vanity:           {category: counter, shape: box, size_m: [[0.48, 0.55], [0.8, 1.3], [0.82, 0.88]], place: wall, color: [200, 195, 185]}
  laundry_counter:  {category: counter, shape: box, size_m: [[0.55, 0.62], [0.9, 1.5], [0.88, 0.92]], place: wall, color: [190, 190, 185]}
  fireplace:        {category: fireplace, shape: fireplace, size_m: [[0.4, 0.6], [1.2, 1.7], [1.0, 1.25]], place: wall, color: [150, 75, 60]}
  treadmill:        {category: gym_equipment, shape: treadmill, size_m: [[1.6, 1.9], [0.7, 0.85], [1.2, 1.4]], place: free, clearance_m: 0.6, color: [50, 50, 55]}
  exercise_bike:    {category: gym_equipment, shape: treadmill, size_m: [[1.0, 1.2], [0.5, 0.6], [1.1, 1.3]], place: free, clearance_m: 0.6, color: [180, 40, 40]}
  weight_bench:     {category: gym_equipment, shape: table, size_m: [[1.1, 1.3], [0.35, 0.45], [0.42, 0.5]], place: free, clearance_m: 0.6, color: [30, 30, 35]}
  armchair:         {category: seating, shape: sofa, size_m: [[0.8, 0.92], [0.78, 0.95], [0.8, 0.95]], place: corner, color: [130, 100, 150]}
  bench:            {category: seating, shape: table, size_m: [[0.36, 0.42], [0.9, 1.3], [0.42, 0.48]], place: wall, color: [120, 90, 60]}
  clothes_rack:     {category: clothes, shape: clothes_rack, size_m: [[0.45, 0.55], [0.9, 1.5], [1.6, 1.8]], place: wall, color: [150, 60, 110]}
  clothes_pile:     {category: clothes, shape: box, size_m: [[0.3, 0.45], [0.35, 0.55], [0.08, 0.2]], place: on, parent: [bed, laundry_counter, washing_machine, dresser, side_chair, armchair], color: [70, 110, 170]}
  # --- non-goal furniture (context for the multi-object map) -----------------------------
  floor_lamp:       {category: lamp, shape: lamp, size_m: [[0.3, 0.4], [0.3, 0.4], [1.4, 1.7]], place: corner, color: [230, 210, 150]}
  table_lamp:       {category: lamp, shape: lamp, size_m: [[0.2, 0.28], [0.2, 0.28], [0.35, 0.5]], place: on, parent: [nightstand, side_table, desk, console_table], color: [230, 210, 150]}
  bookshelf:        {category: shelf, shape: shelf, size_m: [[0.3, 0.38], [0.7, 1.2], [1.4, 2.0]], place: wall, color: [160, 120, 80]}
  desk:             {category: desk, shape: table, size_m: [[0.6, 0.75], [1.0, 1.6], [0.72, 0.76]], place: wall, color: [170, 130, 90]}
  wardrobe:         {category: wardrobe, shape: box, size_m: [[0.55, 0.65], [0.9, 1.8], [1.9, 2.2]], place: wall, color: [185, 150, 110]}
  fridge:           {category: appliance, shape: box, size_m: [[0.65, 0.72], [0.6, 0.85], [1.7, 1.9]], place: corner, color: [225, 228, 232]}
  stove:            {category: appliance, shape: box, size_m: [[0.6, 0.65], [0.6, 0.75], [0.88, 0.92]], place: wall, color: [80, 80, 85]}
  washing_machine:  {category: appliance, shape: box, size_m: [[0.58, 0.62], [0.6, 0.62], [0.85, 0.88]], place: wall, color: [240, 240, 240]}
  dryer:            {category: appliance, shape: box, size_m: [[0.58, 0.62], [0.6, 0.62], [0.85, 0.88]], place: wall, color: [230, 230, 235]}

# P(kind | room type): probability the room gets the kind, and how many.
# Kinds are placed in the order listed (parents before the kinds that need them).
rooms:
  living_room:
    sofa: {p: 0.95, count: [1, 1]}
    armchair: {p: 0.6, count: [1, 2]}
    coffee_table: {p: 0.8, count: [1, 1]}
    tv_stand: {p: 0.7, count: [1, 1]}
    fireplace: {p: 0.45, count: [1, 1]}
    bookshelf: {p: 0.45, count: [1, 2]}
    side_table: {p: 0.4, count: [1, 2]}
    side_chair: {p: 0.15, count: [1, 1]}
    floor_plant: {p: 0.6, count: [1, 2]}
    floor_lamp: {p: 0.55, count: [1, 1]}
    footstool: {p: 0.2, count: [1, 1]}
    treadmill: {p: 0.03, count: [1, 1]}
    sofa_cushion: {p: 0.8, count: [1, 4]}
    stand_tv: {p: 0.8, count: [1, 1]}
    wall_tv: {p: 0.25, count: [1, 1]}
    picture: {p: 0.75, count: [1, 3]}
    table_plant: {p: 0.3, count: [1, 1]}
    table_lamp: {p: 0.3, count: [1, 1]}
    clothes_pile: {p: 0.05, count: [1, 1]}
  kitchen:
    kitchen_counter: {p: 1.0, count: [1, 3]}
    fridge: {p: 0.95, count: [1, 1]}
    stove: {p: 0.9, count: [1, 1]}
    tall_cabinet: {p: 0.45, count: [1, 2]}
    kitchen_table: {p: 0.4, count: [1, 1]}
    dining_chair: {p: 0.9, count: [2, 4]}
    bar_stool: {p: 0.45, count: [1, 3]}
    kitchen_sink: {p: 0.92, count: [1, 1]}
    wall_cabinet: {p: 0.7, count: [1, 3]}
    floor_plant: {p: 0.15, count: [1, 1]}
    table_plant: {p: 0.25, count: [1, 1]}
    towel: {p: 0.3, count: [1, 1]}
    picture: {p: 0.25, count: [1, 1]}
    wall_tv: {p: 0.08, count: [1, 1]}
  dining_room:
    dining_table: {p: 1.0, count: [1, 1]}
    dining_chair: {p: 1.0, count: [4, 6]}
    sideboard: {p: 0.6, count: [1, 1]}
    floor_plant: {p: 0.4, count: [1, 2]}
    floor_lamp: {p: 0.15, count: [1, 1]}
    table_plant: {p: 0.4, count: [1, 1]}
    picture: {p: 0.65, count: [1, 2]}
    stand_tv: {p: 0.1, count: [1, 1]}
  bedroom:
    bed: {p: 1.0, count: [1, 1]}
    nightstand: {p: 0.8, count: [1, 2]}
    wardrobe: {p: 0.55, count: [1, 1]}
    dresser: {p: 0.5, count: [1, 1]}
    desk: {p: 0.15, count: [1, 1]}
    desk_chair: {p: 0.9, count: [1, 1]}
    side_chair: {p: 0.25, count: [1, 1]}
    armchair: {p: 0.12, count: [1, 1]}
    storage_cabinet: {p: 0.12, count: [1, 1]}
    floor_plant: {p: 0.2, count: [1, 1]}
    floor_lamp: {p: 0.2, count: [1, 1]}
    exercise_bike: {p: 0.04, count: [1, 1]}
    pillow: {p: 0.85, count: [1, 2]}
    table_lamp: {p: 0.5, count: [1, 2]}
    stand_tv: {p: 0.25, count: [1, 1]}
    wall_tv: {p: 0.1, count: [1, 1]}
    computer_monitor: {p: 0.6, count: [1, 1]}
    clothes_pile: {p: 0.35, count: [1, 2]}
    picture: {p: 0.6, count: [1, 2]}
    table_plant: {p: 0.1, count: [1, 1]}
  bathroom:
    toilet: {p: 0.97, count: [1, 1]}
    shower: {p: 0.55, count: [1, 1]}
    bathtub: {p: 0.5, count: [1, 1]}
    vanity: {p: 0.45, count: [1, 1]}
    bathroom_sink: {p: 0.9, count: [1, 1], unless: [vanity]}
    vanity_sink: {p: 1.0, count: [1, 1]}
    bathroom_cabinet: {p: 0.45, count: [1, 1]}
    towel: {p: 0.85, count: [1, 2]}
    floor_plant: {p: 0.12, count: [1, 1]}
    footstool: {p: 0.08, count: [1, 1]}
    picture: {p: 0.2, count: [1, 1]}
  office:
    desk: {p: 0.95, count: [1, 1]}
    desk_chair: {p: 0.95, count: [1, 1]}
    bookshelf: {p: 0.7, count: [1, 2]}
    storage_cabinet: {p: 0.55, count: [1, 1]}
    armchair: {p: 0.2, count: [1, 1]}
    side_table: {p: 0.15, count: [1, 1]}
    floor_plant: {p: 0.4, count: [1, 1]}
    floor_lamp: {p: 0.3, count: [1, 1]}
    exercise_bike: {p: 0.05, count: [1, 1]}
    computer_monitor: {p: 0.85, count: [1, 2]}
    table_lamp: {p: 0.3, count: [1, 1]}
    sofa_cushion: {p: 0.3, count: [1, 1]}
    picture: {p: 0.45, count: [1, 2]}
    table_plant: {p: 0.15, count: [1, 1]}
  hallway:
    bench: {p: 0.25, count: [1, 1]}
    hall_chest: {p: 0.25, count: [1, 1]}
    console_table: {p: 0.2, count: [1, 1]}
    floor_plant: {p: 0.25, count: [1, 1]}
    picture: {p: 0.55, count: [1, 3]}
    table_plant: {p: 0.3, count: [1, 1]}
    table_lamp: {p: 0.2, count: [1, 1]}
  laundry:
    washing_machine: {p: 1.0, count: [1, 1]}
    dryer: {p: 0.6, count: [1, 1]}
    laundry_counter: {p: 0.45, count: [1, 1]}
    utility_sink: {p: 0.5, count: [1, 1]}
    storage_cabinet: {p: 0.4, count: [1, 1]}
    wall_cabinet: {p: 0.4, count: [1, 1]}
    clothes_rack: {p: 0.3, count: [1, 1]}
    clothes_pile: {p: 0.8, count: [1, 2]}
    towel: {p: 0.55, count: [1, 2]}
  gym:
    treadmill: {p: 0.75, count: [1, 1]}
    exercise_bike: {p: 0.6, count: [1, 1]}
    weight_bench: {p: 0.6, count: [1, 1]}
    bench: {p: 0.2, count: [1, 1]}
    footstool: {p: 0.15, count: [1, 1]}
    storage_cabinet: {p: 0.2, count: [1, 1]}
    floor_plant: {p: 0.2, count: [1, 1]}
    wall_tv: {p: 0.4, count: [1, 1]}
    towel: {p: 0.45, count: [1, 1]}
    picture: {p: 0.2, count: [1, 1]}
  closet:
    clothes_rack: {p: 1.0, count: [1, 2]}
    bookshelf: {p: 0.35, count: [1, 1]}
    dresser: {p: 0.3, count: [1, 1]}
    footstool: {p: 0.1, count: [1, 1]}
    clothes_pile: {p: 0.3, count: [1, 1]}
