# The stiff and extreme cases `raycross stability` runs in every datapath format, and in fp64 on
# records stored in fp32, fp16 and bf16 (rec-fp32, rec-fp16, rec-bf16), against the exact
# reference (sc_models/cli/stability.h). may_fail lists the formats whose error bound does not
# hold on the case, and why; any other failure is a defect. A case with `rom` reads its
# sin/cos from that table ROM (entries, word_frac_bits, interpolation), and its expected
# results are the exact reference on the ROM's own values; the others use exact sin/cos.
cases:
  - {name: axis_div0, scene: axis_div0.yaml, what: "axis-aligned rays, div = 0 on four faces"}
  - {name: in_face_plane, scene: in_face_plane.yaml, what: "rays lying in a face plane (div = 0, dev = 0)"}
  - {name: along_edge, scene: along_edge.yaml, what: "rays along an edge, in two face planes"}
  - {name: through_vertex, scene: through_vertex.yaml, what: "entry through a vertex or an edge: exact entry-face ties"}
  - {name: grazing_edge, scene: grazing_edge.yaml, what: "rays touching an edge: t_in = t_out, a miss"}
  - {name: origin_on_face, scene: origin_on_face.yaml, what: "origin on the entry face: t = 0"}
  - {name: origin_inside, scene: origin_inside.yaml, what: "origin inside: not a hit"}
  - {name: behind, scene: behind.yaml, what: "object behind the ray"}
  - {name: negative_zero, scene: negative_zero.yaml, what: "-0.0 direction and origin components"}
  - {name: nearly_parallel, scene: nearly_parallel.yaml, what: "|div| from 1e-10 down to 1e-30",
     may_fail: [fp16, bf16], why: "an origin 1e-6 inside the x = 1 plane is below their resolution (2^-11, 2^-8): it rounds onto the plane, the exit face gives t = 0 and the ray misses"}
  - {name: far_face_on, scene: far_face_on.yaml, what: "origin 1e7 away, face-on",
     may_fail: [fp16, bf16, fixed, rec-fp16], why: "fp16 overflows (max 65504), as does the position 1e7 stored in fp16; bf16 resolves 1e7 only to 65536, far more than the object; Q20.24 saturates at 2^19"}
  - {name: far_oblique, scene: far_oblique.yaml, what: "origin 1e7 away, oblique",
     may_fail: [fp16, bf16, fixed, rec-fp16, rec-bf16], why: "as far_face_on: the range of fp16 and Q20.24, the resolution of bf16 at 1e7; stored in fp16 the position overflows, in bf16 it moves by 27008 along z and the oblique rays pass beside the object"}
  - {name: thin_slabs, scene: thin_slabs.yaml, what: "0.002-thick slabs at 10, 1e3 and 1e5",
     may_fail: [fp32, fp16, bf16, rec-fp16], why: "a slab vanishes once the ulp at its distance exceeds its thickness: fp32 at 1e5 (ulp 0.0078), fp16 and bf16 already at 10; stored in fp16 the position 1e5 overflows (65504)"}
  - {name: gimbal_lock, scene: gimbal_lock.yaml, what: "theta = 90: equivalent angle triples"}
  - {name: angle_wrap, scene: angle_wrap.yaml, what: "0, 360, 720, -180, 180 degrees"}
  - {name: interpolated_rom, scene: interpolated_rom.yaml, rom: {entries: 64, word_frac_bits: 12, interpolation: linear},
     what: "non-orthogonal D from a 64-entry interpolated ROM: against the exact reference on the ROM's sin/cos"}
  - {name: shared_face, scene: shared_face.yaml, what: "two objects sharing a face: no ray between them",
     may_fail: [fp32, fp16, bf16, fixed], why: "rays 1e-12 from the shared face are below their resolution at |O - P| ~ 1, so either object may win (every ray still hits)"}
  - {name: equal_t, scene: equal_t.yaml, what: "equal t from two objects: the lowest index wins"}
  - {name: log_coordinates, scene: log_coordinates.yaml, what: "coordinates from 1e-8 to 1e8",
     may_fail: [fp16, fixed, rec-fp16], why: "a 2e-8 cube is below the smallest fp16 subnormal (6e-8), in the datapath and stored (its planes and position round to 0 or 6e-8), and below the Q20.24 step (6e-8); 3e8 is beyond the Q20.24 range"}
  - {name: fixed_overflow, scene: fixed_overflow.yaml, what: "coordinates beyond a Q20.24 word",
     may_fail: [fp16, bf16, fixed, rec-fp16], why: "1e6 is beyond fp16 (65504), in the datapath and stored, and beyond Q20.24 (2^19); bf16 resolves it only to 4096"}
