# Furniture and room priors of the `mp3d` generator profile (`sonar scene generate --profile
# mp3d`): single-floor houses at the scale of Matterport3D's buildings, for the hard benchmark
# (docs/benchmark.md). Same format as room_objects.yaml (read that file's header first); this
# file keeps all of its furniture kinds (`kinds_from`) and adds clutter and the kinds of the
# extra room types.
#
# What differs from the default profile, and why (the numbers MP3D is known by are in
# docs/benchmark.md):
#   - 14-30 rooms, about 23 on average (MP3D: about 23 annotated regions per building), in up
#     to three corridor wings around a public block, so paths are long and turn; many small
#     rooms (closets, toilets, utility rooms) that have to be visited one by one;
#   - room types beyond the default ten, after MP3D's region labels: entryway/foyer, family/TV
#     room, toilet, utility room, garage, porch/balcony, rec/game room, library;
#   - bigger rooms (navigable area 120-450 m2 per house, mean about 285; MP3D about 336 per
#     scene over all its floors);
#   - narrow doors (0.7-0.9 m; the body is 0.36 m across);
#   - clutter: columns, partitions, tall free-standing shelves, boxes and small floor clutter
#     (category `other`: obstacles the camera sees that no detector names), more plants.

format_version: 1
profile: mp3d
kinds_from: room_objects.yaml

program:
  always: [entryway, living_room, kitchen, dining_room, bathroom, bedroom, bedroom]
  hallway_from_rooms: 6
  room_count: [14, 30]
  rooms_per_corridor: 8          # one corridor wing per 8 rooms, at most 3 wings
  max_corridors: 3
  band_max_aspect: 3.0           # small band rooms (toilets, closets) at least depth / 3 wide
  public_rooms: [entryway, living_room, dining_room, family_room, rec_room, library, porch]
  kitchen_public_p: 0.7
  leaf_rooms: [closet, bathroom, toilet_room, porch]
  entry_rooms: [entryway, hallway, living_room]
  windowless_rooms: [closet, hallway, laundry, utility_room]
  high_sill_rooms: [bathroom, toilet_room]
  extra_weights: {bedroom: 3.0, bathroom: 2.2, closet: 2.0, office: 1.2, laundry: 1.0, gym: 0.6,
                  family_room: 1.0, toilet_room: 1.4, utility_room: 1.0, garage: 0.7, porch: 0.8,
                  rec_room: 0.6, library: 0.5}
  extra_caps: {bedroom: 7, bathroom: 6, closet: 6, office: 2, laundry: 1, gym: 1, family_room: 1,
               toilet_room: 3, utility_room: 2, garage: 1, porch: 2, rec_room: 1, library: 1}
  corridor_width_m: [1.3, 1.8]
  band_depth_m: [3.8, 5.6]
  wall_height_m: [2.5, 3.2]
  exterior_wall_thickness_m: 0.2
  interior_wall_thickness_m: 0.1
  door_width_m: [0.7, 0.9]
  door_height_m: 2.05
  floor_area_m2: [150, 1100]

# Houses of 2 or 3 storeys (`--floors`; the floors splits). Each storey is laid out as a house of
# its own, from the programme above with these keys replaced. What a building's rooms are is
# shared among its floors, as in MP3D's houses: the public rooms, the kitchen and a toilet on the
# ground floor, the bedrooms and bathrooms upstairs, so that many a category is on one floor only
# and a goal can be on another floor than the start with none on the start's. Rooms per floor
# are about half a single-floor house's, so that a 2-storey house has about as many rooms (23)
# and as much navigable area (about 336 m2) over all its floors as an MP3D building.
storeys:
  ground:
    room_count: [8, 15]
    floor_area_m2: [90, 700]
    always: [entryway, living_room, kitchen, dining_room, toilet_room]
    extra_weights: {family_room: 1.0, office: 1.0, laundry: 1.0, utility_room: 0.8, garage: 0.7,
                    porch: 0.8, rec_room: 0.6, library: 0.5, toilet_room: 0.5, gym: 0.5,
                    bedroom: 0.6, bathroom: 0.4, closet: 0.6}
    extra_caps: {family_room: 1, office: 1, laundry: 1, utility_room: 2, garage: 1, porch: 2,
                 rec_room: 1, library: 1, toilet_room: 2, gym: 1, bedroom: 1, bathroom: 1,
                 closet: 1}
  upper:
    room_count: [6, 12]
    floor_area_m2: [70, 600]
    always: [family_room, bedroom, bedroom, bathroom]
    public_rooms: [family_room, library]
    entry_rooms: [hallway, family_room]
    extra_weights: {bedroom: 3.0, bathroom: 2.0, closet: 2.0, office: 0.8, laundry: 0.5,
                    toilet_room: 0.5, gym: 0.3, library: 0.3, utility_room: 0.3}
    extra_caps: {bedroom: 5, bathroom: 4, closet: 5, office: 1, laundry: 1, toilet_room: 1,
                 gym: 1, library: 1, utility_room: 1}

room_types:
  living_room:  {area_m2: [37, 64], min_side_m: 3.8}
  family_room:  {area_m2: [25, 46], min_side_m: 3.4}
  kitchen:      {area_m2: [17, 32], min_side_m: 2.8}
  dining_room:  {area_m2: [18, 32], min_side_m: 3.0}
  entryway:     {area_m2: [8, 18],  min_side_m: 2.0}
  bedroom:      {area_m2: [17, 32], min_side_m: 2.8}
  bathroom:     {area_m2: [5.5, 12], min_side_m: 1.8}
  toilet_room:  {area_m2: [2.0, 3.5], min_side_m: 1.2}
  closet:       {area_m2: [3, 7],   min_side_m: 1.4}
  office:       {area_m2: [13, 22], min_side_m: 2.6}
  laundry:      {area_m2: [4.5, 9], min_side_m: 1.8}
  utility_room: {area_m2: [4, 9],   min_side_m: 1.7}
  gym:          {area_m2: [18, 30], min_side_m: 3.0}
  garage:       {area_m2: [28, 42], min_side_m: 4.0}
  porch:        {area_m2: [12, 25], min_side_m: 2.2}
  rec_room:     {area_m2: [23, 41], min_side_m: 3.4}
  library:      {area_m2: [14, 25], min_side_m: 2.8}
  hallway:      {area_m2: [0, 0],   min_side_m: 1.2}   # sized by the corridor

kinds:
  # --- clutter and occluders (not goals; `other` has no label) ---------------------------
  column:         {category: other, shape: box, size_m: [[0.3, 0.45], [0.3, 0.45], [2.45, 2.5]], place: free, clearance_m: 0.7, color: [235, 232, 225]}
  partition:      {category: other, shape: box, size_m: [[0.06, 0.1], [1.0, 1.8], [1.5, 1.9]], place: free, clearance_m: 0.7, color: [205, 200, 190]}
  divider_shelf:  {category: shelf, shape: shelf, size_m: [[0.3, 0.4], [0.9, 1.4], [1.6, 2.0]], place: free, clearance_m: 0.7, color: [150, 115, 80]}
  storage_boxes:  {category: other, shape: box, size_m: [[0.4, 0.6], [0.4, 0.8], [0.3, 0.9]], place: corner, color: [180, 150, 110]}
  floor_clutter:  {category: other, shape: box, size_m: [[0.25, 0.5], [0.25, 0.5], [0.2, 0.5]], place: free, clearance_m: 0.45, color: [120, 130, 150]}
  mirror:         {category: other, shape: box, size_m: [[0.02, 0.03], [0.4, 0.9], [0.6, 1.1]], place: hung, height_m: [1.3, 1.6], color: [200, 210, 215]}
  car:            {category: other, shape: box, size_m: [[4.0, 4.6], [1.7, 1.9], [1.4, 1.6]], place: free, clearance_m: 0.6, color: [90, 30, 30]}
  water_heater:   {category: appliance, shape: box, size_m: [[0.5, 0.6], [0.5, 0.6], [1.4, 1.7]], place: corner, color: [220, 220, 215]}
  # --- furniture of the extra room types ---------------------------------------------------
  workbench:      {category: table, shape: table, size_m: [[0.6, 0.75], [1.4, 2.0], [0.88, 0.95]], place: wall, color: [150, 120, 80]}
  pool_table:     {category: table, shape: table, size_m: [[1.3, 1.5], [2.3, 2.6], [0.78, 0.82]], place: free, clearance_m: 0.9, color: [30, 110, 60]}
  patio_table:    {category: table, shape: table, size_m: [[0.7, 0.9], [0.7, 1.2], [0.7, 0.75]], place: free, clearance_m: 0.7, color: [200, 200, 195]}
  bar_counter:    {category: counter, shape: box, size_m: [[0.55, 0.65], [1.4, 2.4], [1.0, 1.1]], place: wall, color: [110, 70, 45]}
  coat_rack:      {category: clothes, shape: clothes_rack, size_m: [[0.4, 0.5], [0.6, 1.0], [1.6, 1.8]], place: wall, color: [100, 70, 50]}
  shoe_cabinet:   {category: cabinet, shape: box, size_m: [[0.3, 0.38], [0.7, 1.2], [0.8, 1.1]], place: wall, color: [200, 190, 170]}
  bar_stool:      {category: stool, shape: stool, size_m: [[0.36, 0.42], [0.36, 0.42], [0.62, 0.76]], place: front, parent: [kitchen_counter, bar_counter], color: [90, 60, 40]}

rooms:
  entryway:
    shoe_cabinet: {p: 0.5, count: [1, 1]}
    bench: {p: 0.45, count: [1, 1]}
    hall_chest: {p: 0.3, count: [1, 1]}
    console_table: {p: 0.35, count: [1, 1]}
    coat_rack: {p: 0.4, count: [1, 1]}
    side_chair: {p: 0.2, count: [1, 1]}
    floor_plant: {p: 0.5, count: [1, 2]}
    column: {p: 0.15, count: [1, 2]}
    floor_clutter: {p: 0.35, count: [1, 2]}
    mirror: {p: 0.4, count: [1, 1]}
    picture: {p: 0.6, count: [1, 2]}
    table_plant: {p: 0.3, count: [1, 1]}
    table_lamp: {p: 0.25, count: [1, 1]}
  living_room:
    sofa: {p: 0.95, count: [1, 2]}
    armchair: {p: 0.7, count: [1, 3]}
    coffee_table: {p: 0.85, count: [1, 1]}
    tv_stand: {p: 0.6, count: [1, 1]}
    fireplace: {p: 0.5, count: [1, 1]}
    bookshelf: {p: 0.5, count: [1, 2]}
    side_table: {p: 0.5, count: [1, 2]}
    side_chair: {p: 0.25, count: [1, 2]}
    column: {p: 0.25, count: [1, 2]}
    partition: {p: 0.35, count: [1, 2]}
    divider_shelf: {p: 0.3, count: [1, 2]}
    floor_plant: {p: 0.7, count: [1, 3]}
    floor_lamp: {p: 0.6, count: [1, 2]}
    footstool: {p: 0.3, count: [1, 1]}
    floor_clutter: {p: 0.4, count: [1, 2]}
    sofa_cushion: {p: 0.85, count: [2, 5]}
    stand_tv: {p: 0.8, count: [1, 1]}
    wall_tv: {p: 0.2, count: [1, 1]}
    picture: {p: 0.85, count: [1, 4]}
    mirror: {p: 0.15, count: [1, 1]}
    table_plant: {p: 0.35, count: [1, 2]}
    table_lamp: {p: 0.4, count: [1, 2]}
    clothes_pile: {p: 0.05, count: [1, 1]}
  family_room:
    sofa: {p: 0.95, count: [1, 1]}
    armchair: {p: 0.6, count: [1, 2]}
    coffee_table: {p: 0.7, count: [1, 1]}
    tv_stand: {p: 0.85, count: [1, 1]}
    bookshelf: {p: 0.35, count: [1, 2]}
    fireplace: {p: 0.2, count: [1, 1]}
    side_table: {p: 0.35, count: [1, 1]}
    storage_boxes: {p: 0.2, count: [1, 1]}
    column: {p: 0.15, count: [1, 1]}
    partition: {p: 0.1, count: [1, 1]}
    floor_plant: {p: 0.5, count: [1, 2]}
    floor_lamp: {p: 0.5, count: [1, 1]}
    footstool: {p: 0.35, count: [1, 2]}
    floor_clutter: {p: 0.5, count: [1, 3]}
    treadmill: {p: 0.05, count: [1, 1]}
    sofa_cushion: {p: 0.85, count: [1, 4]}
    stand_tv: {p: 0.9, count: [1, 1]}
    wall_tv: {p: 0.2, count: [1, 1]}
    picture: {p: 0.6, count: [1, 3]}
    table_plant: {p: 0.2, count: [1, 1]}
    table_lamp: {p: 0.3, count: [1, 1]}
    clothes_pile: {p: 0.1, count: [1, 1]}
  rec_room:
    pool_table: {p: 0.6, count: [1, 1]}
    bar_counter: {p: 0.45, count: [1, 1]}
    bar_stool: {p: 0.9, count: [2, 4]}
    sofa: {p: 0.6, count: [1, 1]}
    armchair: {p: 0.5, count: [1, 2]}
    tv_stand: {p: 0.5, count: [1, 1]}
    coffee_table: {p: 0.4, count: [1, 1]}
    side_chair: {p: 0.3, count: [1, 2]}
    bookshelf: {p: 0.25, count: [1, 1]}
    column: {p: 0.2, count: [1, 2]}
    storage_boxes: {p: 0.2, count: [1, 1]}
    floor_plant: {p: 0.4, count: [1, 2]}
    floor_clutter: {p: 0.45, count: [1, 3]}
    exercise_bike: {p: 0.1, count: [1, 1]}
    sofa_cushion: {p: 0.5, count: [1, 3]}
    stand_tv: {p: 0.8, count: [1, 1]}
    wall_tv: {p: 0.4, count: [1, 1]}
    picture: {p: 0.6, count: [1, 3]}
    table_lamp: {p: 0.2, count: [1, 1]}
  library:
    bookshelf: {p: 1.0, count: [2, 5]}
    divider_shelf: {p: 0.35, count: [1, 2]}
    armchair: {p: 0.7, count: [1, 2]}
    sofa: {p: 0.3, count: [1, 1]}
    desk: {p: 0.5, count: [1, 1]}
    desk_chair: {p: 0.9, count: [1, 1]}
    side_table: {p: 0.4, count: [1, 2]}
    coffee_table: {p: 0.3, count: [1, 1]}
    floor_lamp: {p: 0.6, count: [1, 2]}
    floor_plant: {p: 0.4, count: [1, 1]}
    footstool: {p: 0.2, count: [1, 1]}
    fireplace: {p: 0.15, count: [1, 1]}
    computer_monitor: {p: 0.3, count: [1, 1]}
    sofa_cushion: {p: 0.4, count: [1, 2]}
    picture: {p: 0.6, count: [1, 2]}
    table_lamp: {p: 0.5, count: [1, 2]}
    table_plant: {p: 0.2, count: [1, 1]}
  porch:
    bench: {p: 0.4, count: [1, 1]}
    armchair: {p: 0.3, count: [1, 2]}
    side_chair: {p: 0.6, count: [1, 2]}
    patio_table: {p: 0.6, count: [1, 1]}
    floor_plant: {p: 0.85, count: [1, 4]}
    column: {p: 0.35, count: [1, 2]}
    storage_boxes: {p: 0.15, count: [1, 1]}
    floor_clutter: {p: 0.3, count: [1, 2]}
    sofa_cushion: {p: 0.3, count: [1, 2]}
    table_plant: {p: 0.35, count: [1, 1]}
  kitchen:
    kitchen_counter: {p: 1.0, count: [2, 4]}
    fridge: {p: 0.95, count: [1, 1]}
    stove: {p: 0.9, count: [1, 1]}
    tall_cabinet: {p: 0.55, count: [1, 2]}
    kitchen_table: {p: 0.45, count: [1, 1]}
    dining_chair: {p: 0.9, count: [2, 4]}
    bar_stool: {p: 0.55, count: [1, 4]}
    column: {p: 0.1, count: [1, 1]}
    floor_clutter: {p: 0.35, count: [1, 2]}
    kitchen_sink: {p: 0.95, count: [1, 1]}
    wall_cabinet: {p: 0.75, count: [1, 4]}
    floor_plant: {p: 0.2, count: [1, 1]}
    table_plant: {p: 0.3, count: [1, 2]}
    towel: {p: 0.35, count: [1, 1]}
    picture: {p: 0.3, count: [1, 1]}
    wall_tv: {p: 0.1, count: [1, 1]}
  dining_room:
    dining_table: {p: 1.0, count: [1, 1]}
    dining_chair: {p: 1.0, count: [4, 8]}
    sideboard: {p: 0.65, count: [1, 2]}
    tall_cabinet: {p: 0.2, count: [1, 1]}
    column: {p: 0.2, count: [1, 2]}
    floor_plant: {p: 0.5, count: [1, 2]}
    floor_lamp: {p: 0.15, count: [1, 1]}
    table_plant: {p: 0.45, count: [1, 1]}
    picture: {p: 0.75, count: [1, 3]}
    mirror: {p: 0.2, count: [1, 1]}
    stand_tv: {p: 0.1, count: [1, 1]}
  bedroom:
    bed: {p: 1.0, count: [1, 1]}
    nightstand: {p: 0.85, count: [1, 2]}
    wardrobe: {p: 0.6, count: [1, 2]}
    dresser: {p: 0.55, count: [1, 1]}
    desk: {p: 0.2, count: [1, 1]}
    desk_chair: {p: 0.9, count: [1, 1]}
    side_chair: {p: 0.3, count: [1, 1]}
    armchair: {p: 0.2, count: [1, 1]}
    storage_cabinet: {p: 0.15, count: [1, 1]}
    storage_boxes: {p: 0.2, count: [1, 1]}
    footstool: {p: 0.15, count: [1, 1]}
    floor_plant: {p: 0.25, count: [1, 1]}
    floor_lamp: {p: 0.25, count: [1, 1]}
    floor_clutter: {p: 0.45, count: [1, 2]}
    exercise_bike: {p: 0.04, count: [1, 1]}
    pillow: {p: 0.9, count: [1, 3]}
    table_lamp: {p: 0.55, count: [1, 2]}
    stand_tv: {p: 0.3, count: [1, 1]}
    wall_tv: {p: 0.12, count: [1, 1]}
    computer_monitor: {p: 0.6, count: [1, 1]}
    clothes_pile: {p: 0.4, count: [1, 2]}
    picture: {p: 0.65, count: [1, 3]}
    mirror: {p: 0.2, count: [1, 1]}
    table_plant: {p: 0.1, count: [1, 1]}
  bathroom:
    toilet: {p: 0.95, count: [1, 1]}
    shower: {p: 0.6, count: [1, 1]}
    bathtub: {p: 0.5, count: [1, 1]}
    vanity: {p: 0.55, count: [1, 1]}
    bathroom_sink: {p: 0.9, count: [1, 1], unless: [vanity]}
    vanity_sink: {p: 1.0, count: [1, 2]}
    bathroom_cabinet: {p: 0.5, count: [1, 1]}
    storage_boxes: {p: 0.1, count: [1, 1]}
    towel: {p: 0.85, count: [1, 3]}
    floor_plant: {p: 0.15, count: [1, 1]}
    footstool: {p: 0.1, count: [1, 1]}
    mirror: {p: 0.5, count: [1, 1]}
    picture: {p: 0.2, count: [1, 1]}
  toilet_room:
    toilet: {p: 1.0, count: [1, 1]}
    bathroom_sink: {p: 0.55, count: [1, 1]}
    towel: {p: 0.5, count: [1, 1]}
    mirror: {p: 0.3, count: [1, 1]}
    picture: {p: 0.25, count: [1, 1]}
  office:
    desk: {p: 0.95, count: [1, 2]}
    desk_chair: {p: 0.95, count: [1, 1]}
    bookshelf: {p: 0.75, count: [1, 3]}
    storage_cabinet: {p: 0.6, count: [1, 2]}
    armchair: {p: 0.25, count: [1, 1]}
    side_table: {p: 0.15, count: [1, 1]}
    partition: {p: 0.15, count: [1, 1]}
    storage_boxes: {p: 0.3, count: [1, 2]}
    floor_plant: {p: 0.45, count: [1, 2]}
    floor_lamp: {p: 0.3, count: [1, 1]}
    floor_clutter: {p: 0.3, count: [1, 2]}
    exercise_bike: {p: 0.05, count: [1, 1]}
    computer_monitor: {p: 0.85, count: [1, 2]}
    table_lamp: {p: 0.3, count: [1, 1]}
    sofa_cushion: {p: 0.3, count: [1, 1]}
    picture: {p: 0.5, count: [1, 2]}
    table_plant: {p: 0.15, count: [1, 1]}
  hallway:
    bench: {p: 0.2, count: [1, 1]}
    hall_chest: {p: 0.3, count: [1, 1]}
    console_table: {p: 0.25, count: [1, 1]}
    storage_cabinet: {p: 0.1, count: [1, 1]}
    floor_plant: {p: 0.3, count: [1, 2]}
    floor_clutter: {p: 0.2, count: [1, 1]}
    picture: {p: 0.7, count: [1, 4]}
    mirror: {p: 0.15, count: [1, 1]}
    table_plant: {p: 0.3, count: [1, 1]}
    table_lamp: {p: 0.2, count: [1, 1]}
  laundry:
    washing_machine: {p: 1.0, count: [1, 1]}
    dryer: {p: 0.7, count: [1, 1]}
    laundry_counter: {p: 0.5, count: [1, 1]}
    utility_sink: {p: 0.55, count: [1, 1]}
    storage_cabinet: {p: 0.45, count: [1, 1]}
    storage_boxes: {p: 0.3, count: [1, 1]}
    wall_cabinet: {p: 0.45, count: [1, 2]}
    clothes_rack: {p: 0.35, count: [1, 1]}
    floor_clutter: {p: 0.35, count: [1, 2]}
    clothes_pile: {p: 0.8, count: [1, 3]}
    towel: {p: 0.6, count: [1, 2]}
  utility_room:
    water_heater: {p: 0.6, count: [1, 1]}
    storage_cabinet: {p: 0.6, count: [1, 2]}
    bookshelf: {p: 0.4, count: [1, 2]}
    storage_boxes: {p: 0.8, count: [1, 3]}
    utility_sink: {p: 0.3, count: [1, 1]}
    washing_machine: {p: 0.2, count: [1, 1]}
    floor_clutter: {p: 0.5, count: [1, 3]}
    clothes_pile: {p: 0.15, count: [1, 1]}
    towel: {p: 0.15, count: [1, 1]}
  gym:
    treadmill: {p: 0.75, count: [1, 2]}
    exercise_bike: {p: 0.65, count: [1, 2]}
    weight_bench: {p: 0.65, count: [1, 1]}
    bench: {p: 0.25, count: [1, 1]}
    footstool: {p: 0.15, count: [1, 1]}
    storage_cabinet: {p: 0.25, count: [1, 1]}
    column: {p: 0.15, count: [1, 1]}
    floor_plant: {p: 0.2, count: [1, 1]}
    floor_clutter: {p: 0.3, count: [1, 2]}
    mirror: {p: 0.5, count: [1, 2]}
    wall_tv: {p: 0.45, count: [1, 1]}
    towel: {p: 0.5, count: [1, 2]}
    picture: {p: 0.2, count: [1, 1]}
  garage:
    car: {p: 0.7, count: [1, 2]}
    workbench: {p: 0.6, count: [1, 1]}
    storage_cabinet: {p: 0.6, count: [1, 2]}
    bookshelf: {p: 0.5, count: [1, 2]}
    storage_boxes: {p: 0.9, count: [2, 4]}
    fridge: {p: 0.25, count: [1, 1]}
    utility_sink: {p: 0.2, count: [1, 1]}
    treadmill: {p: 0.1, count: [1, 1]}
    weight_bench: {p: 0.1, count: [1, 1]}
    column: {p: 0.2, count: [1, 2]}
    floor_clutter: {p: 0.7, count: [2, 4]}
    clothes_pile: {p: 0.05, count: [1, 1]}
  closet:
    clothes_rack: {p: 1.0, count: [1, 3]}
    bookshelf: {p: 0.35, count: [1, 1]}
    dresser: {p: 0.35, count: [1, 1]}
    storage_boxes: {p: 0.4, count: [1, 2]}
    footstool: {p: 0.15, count: [1, 1]}
    mirror: {p: 0.3, count: [1, 1]}
    clothes_pile: {p: 0.4, count: [1, 2]}
