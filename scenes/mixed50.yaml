# Mixed scene: 50 objects on a 10 x 5 grid (x from -9 to 9.3, y from -4 to 4, z from 0 to 3)
# cycling through the cube, tetrahedron, octahedron, dodecahedron and the 12- and 18-gon
# bipyramids (6 to 36 faces), each turned by its own angles; a 64 x 48 camera at z = -25 sees
# them all. The double-precision reference finds about 882 of the 3072 pixels hitting an
# object, and 50 of the 50 objects nearest for at least one pixel.
prototypes:
  cube:
    vertices:
      - [-1, -1, -1]
      - [1, -1, -1]
      - [1, 1, -1]
      - [-1, 1, -1]
      - [-1, -1, 1]
      - [1, -1, 1]
      - [1, 1, 1]
      - [-1, 1, 1]
    faces:
      - [4, 5, 6, 7]
      - [0, 3, 2, 1]
      - [1, 2, 6, 5]
      - [0, 4, 7, 3]
      - [2, 3, 7, 6]
      - [0, 1, 5, 4]
  tetrahedron:
    vertices:
      - [1, 1, 1]
      - [1, -1, -1]
      - [-1, 1, -1]
      - [-1, -1, 1]
    faces:
      - [2, 0, 1]
      - [1, 0, 3]
      - [3, 0, 2]
      - [2, 1, 3]
  octahedron:
    vertices:
      - [1, 0, 0]
      - [-1, 0, 0]
      - [0, 1, 0]
      - [0, -1, 0]
      - [0, 0, 1]
      - [0, 0, -1]
    faces:
      - [4, 0, 2]
      - [2, 0, 5]
      - [3, 0, 4]
      - [5, 0, 3]
      - [2, 1, 4]
      - [5, 1, 2]
      - [4, 1, 3]
      - [3, 1, 5]
  dodecahedron:
    vertices:
      - [-1, -1, -1]
      - [-1, -1, 1]
      - [-1, 1, -1]
      - [-1, 1, 1]
      - [1, -1, -1]
      - [1, -1, 1]
      - [1, 1, -1]
      - [1, 1, 1]
      - [0, -0.6180339887498948, -1.618033988749895]
      - [-0.6180339887498948, -1.618033988749895, 0]
      - [-1.618033988749895, 0, -0.6180339887498948]
      - [0, -0.6180339887498948, 1.618033988749895]
      - [-0.6180339887498948, 1.618033988749895, 0]
      - [-1.618033988749895, 0, 0.6180339887498948]
      - [0, 0.6180339887498948, -1.618033988749895]
      - [0.6180339887498948, -1.618033988749895, 0]
      - [1.618033988749895, 0, -0.6180339887498948]
      - [0, 0.6180339887498948, 1.618033988749895]
      - [0.6180339887498948, 1.618033988749895, 0]
      - [1.618033988749895, 0, 0.6180339887498948]
    faces:
      - [13, 10, 0, 9, 1]
      - [14, 8, 0, 10, 2]
      - [15, 9, 0, 8, 4]
      - [3, 13, 1, 11, 17]
      - [5, 11, 1, 9, 15]
      - [3, 12, 2, 10, 13]
      - [6, 14, 2, 12, 18]
      - [18, 12, 3, 17, 7]
      - [5, 15, 4, 16, 19]
      - [6, 16, 4, 8, 14]
      - [17, 11, 5, 19, 7]
      - [19, 16, 6, 18, 7]
  bipyramid12:
    vertices:
      - [1, 0, 0]
      - [0.8660254037844387, 0.5, 0]
      - [0.5, 0.8660254037844386, 0]
      - [0, 1, 0]
      - [-0.5, 0.8660254037844387, 0]
      - [-0.8660254037844387, 0.5, 0]
      - [-1, 0, 0]
      - [-0.8660254037844388, -0.5, 0]
      - [-0.5, -0.8660254037844384, 0]
      - [0, -1, 0]
      - [0.5, -0.8660254037844386, 0]
      - [0.8660254037844384, -0.5, 0]
      - [0, 0, 1.25]
      - [0, 0, -1.25]
    faces:
      - [12, 0, 1]
      - [13, 1, 0]
      - [12, 1, 2]
      - [13, 2, 1]
      - [12, 2, 3]
      - [13, 3, 2]
      - [12, 3, 4]
      - [13, 4, 3]
      - [12, 4, 5]
      - [13, 5, 4]
      - [12, 5, 6]
      - [13, 6, 5]
      - [12, 6, 7]
      - [13, 7, 6]
      - [12, 7, 8]
      - [13, 8, 7]
      - [12, 8, 9]
      - [13, 9, 8]
      - [12, 9, 10]
      - [13, 10, 9]
      - [12, 10, 11]
      - [13, 11, 10]
      - [12, 11, 0]
      - [13, 0, 11]
  bipyramid18:
    vertices:
      - [1, 0, 0]
      - [0.9396926207859084, 0.3420201433256687, 0]
      - [0.766044443118978, 0.6427876096865393, 0]
      - [0.5, 0.8660254037844386, 0]
      - [0.17364817766693041, 0.984807753012208, 0]
      - [-0.1736481776669303, 0.984807753012208, 0]
      - [-0.5, 0.8660254037844387, 0]
      - [-0.7660444431189779, 0.6427876096865395, 0]
      - [-0.9396926207859083, 0.3420201433256689, 0]
      - [-1, 0, 0]
      - [-0.9396926207859084, -0.34202014332566866, 0]
      - [-0.7660444431189783, -0.6427876096865389, 0]
      - [-0.5, -0.8660254037844384, 0]
      - [-0.17364817766693033, -0.984807753012208, 0]
      - [0.17364817766692997, -0.9848077530122081, 0]
      - [0.5, -0.866025403784439, 0]
      - [0.7660444431189778, -0.6427876096865396, 0]
      - [0.9396926207859084, -0.3420201433256686, 0]
      - [0, 0, 1.25]
      - [0, 0, -1.25]
    faces:
      - [18, 0, 1]
      - [19, 1, 0]
      - [18, 1, 2]
      - [19, 2, 1]
      - [18, 2, 3]
      - [19, 3, 2]
      - [18, 3, 4]
      - [19, 4, 3]
      - [18, 4, 5]
      - [19, 5, 4]
      - [18, 5, 6]
      - [19, 6, 5]
      - [18, 6, 7]
      - [19, 7, 6]
      - [18, 7, 8]
      - [19, 8, 7]
      - [18, 8, 9]
      - [19, 9, 8]
      - [18, 9, 10]
      - [19, 10, 9]
      - [18, 10, 11]
      - [19, 11, 10]
      - [18, 11, 12]
      - [19, 12, 11]
      - [18, 12, 13]
      - [19, 13, 12]
      - [18, 13, 14]
      - [19, 14, 13]
      - [18, 14, 15]
      - [19, 15, 14]
      - [18, 15, 16]
      - [19, 16, 15]
      - [18, 16, 17]
      - [19, 17, 16]
      - [18, 17, 0]
      - [19, 0, 17]
objects:
  - {prototype: cube, position: [-9, -4, 0], angles: [0, -45, 0]}  # 0
  - {prototype: tetrahedron, position: [-7, -4, 2.25], angles: [37, -22, 59]}  # 1
  - {prototype: octahedron, position: [-5, -4, 0.75], angles: [74, 1, 118]}  # 2
  - {prototype: dodecahedron, position: [-3, -4, 3], angles: [111, 24, 177]}  # 3
  - {prototype: bipyramid12, position: [-1, -4, 1.5], angles: [148, -43, 236]}  # 4
  - {prototype: bipyramid18, position: [1, -4, 0], angles: [185, -20, 295]}  # 5
  - {prototype: cube, position: [3, -4, 2.25], angles: [222, 3, 354]}  # 6
  - {prototype: tetrahedron, position: [5, -4, 0.75], angles: [259, 26, 53]}  # 7
  - {prototype: octahedron, position: [7, -4, 3], angles: [296, -41, 112]}  # 8
  - {prototype: dodecahedron, position: [9, -4, 1.5], angles: [333, -18, 171]}  # 9
  - {prototype: bipyramid18, position: [-8.7, -2, 0], angles: [10, 5, 230]}  # 10
  - {prototype: cube, position: [-6.7, -2, 2.25], angles: [47, 28, 289]}  # 11
  - {prototype: tetrahedron, position: [-4.7, -2, 0.75], angles: [84, -39, 348]}  # 12
  - {prototype: octahedron, position: [-2.7, -2, 3], angles: [121, -16, 47]}  # 13
  - {prototype: dodecahedron, position: [-0.7, -2, 1.5], angles: [158, 7, 106]}  # 14
  - {prototype: bipyramid12, position: [1.3, -2, 0], angles: [195, 30, 165]}  # 15
  - {prototype: bipyramid18, position: [3.3, -2, 2.25], angles: [232, -37, 224]}  # 16
  - {prototype: cube, position: [5.3, -2, 0.75], angles: [269, -14, 283]}  # 17
  - {prototype: tetrahedron, position: [7.3, -2, 3], angles: [306, 9, 342]}  # 18
  - {prototype: octahedron, position: [9.3, -2, 1.5], angles: [343, 32, 41]}  # 19
  - {prototype: bipyramid12, position: [-9, 0, 0], angles: [20, -35, 100]}  # 20
  - {prototype: bipyramid18, position: [-7, 0, 2.25], angles: [57, -12, 159]}  # 21
  - {prototype: cube, position: [-5, 0, 0.75], angles: [94, 11, 218]}  # 22
  - {prototype: tetrahedron, position: [-3, 0, 3], angles: [131, 34, 277]}  # 23
  - {prototype: octahedron, position: [-1, 0, 1.5], angles: [168, -33, 336]}  # 24
  - {prototype: dodecahedron, position: [1, 0, 0], angles: [205, -10, 35]}  # 25
  - {prototype: bipyramid12, position: [3, 0, 2.25], angles: [242, 13, 94]}  # 26
  - {prototype: bipyramid18, position: [5, 0, 0.75], angles: [279, 36, 153]}  # 27
  - {prototype: cube, position: [7, 0, 3], angles: [316, -31, 212]}  # 28
  - {prototype: tetrahedron, position: [9, 0, 1.5], angles: [353, -8, 271]}  # 29
  - {prototype: dodecahedron, position: [-8.7, 2, 0], angles: [30, 15, 330]}  # 30
  - {prototype: bipyramid12, position: [-6.7, 2, 2.25], angles: [67, 38, 29]}  # 31
  - {prototype: bipyramid18, position: [-4.7, 2, 0.75], angles: [104, -29, 88]}  # 32
  - {prototype: cube, position: [-2.7, 2, 3], angles: [141, -6, 147]}  # 33
  - {prototype: tetrahedron, position: [-0.7, 2, 1.5], angles: [178, 17, 206]}  # 34
  - {prototype: octahedron, position: [1.3, 2, 0], angles: [215, 40, 265]}  # 35
  - {prototype: dodecahedron, position: [3.3, 2, 2.25], angles: [252, -27, 324]}  # 36
  - {prototype: bipyramid12, position: [5.3, 2, 0.75], angles: [289, -4, 23]}  # 37
  - {prototype: bipyramid18, position: [7.3, 2, 3], angles: [326, 19, 82]}  # 38
  - {prototype: cube, position: [9.3, 2, 1.5], angles: [3, 42, 141]}  # 39
  - {prototype: octahedron, position: [-9, 4, 0], angles: [40, -25, 200]}  # 40
  - {prototype: dodecahedron, position: [-7, 4, 2.25], angles: [77, -2, 259]}  # 41
  - {prototype: bipyramid12, position: [-5, 4, 0.75], angles: [114, 21, 318]}  # 42
  - {prototype: bipyramid18, position: [-3, 4, 3], angles: [151, 44, 17]}  # 43
  - {prototype: cube, position: [-1, 4, 1.5], angles: [188, -23, 76]}  # 44
  - {prototype: tetrahedron, position: [1, 4, 0], angles: [225, 0, 135]}  # 45
  - {prototype: octahedron, position: [3, 4, 2.25], angles: [262, 23, 194]}  # 46
  - {prototype: dodecahedron, position: [5, 4, 0.75], angles: [299, -44, 253]}  # 47
  - {prototype: bipyramid12, position: [7, 4, 3], angles: [336, -21, 312]}  # 48
  - {prototype: bipyramid18, position: [9, 4, 1.5], angles: [13, 2, 11]}  # 49
camera: {eye: [0, 0, -25], look_at: [0, 0, 0], up: [0, 1, 0], fov_deg: 45, width: 64, height: 48}
