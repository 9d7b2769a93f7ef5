id: 015_peach
category: fruit
name: peach
colour: orange
shape: sphere
symmetric: true
size: {length: 0.06105527654290199, width: 0.06306914985179901, height: 0.058444314112421125}
box_centre: [0, 0, 0.028714168613078073]
source: 8 rendered views beside a checkerboard
built_from_views: 8
