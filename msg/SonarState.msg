# The quantized state of the 7 front sonars (node sonar_quantizer; paper section 4.2.2).
# Far zone (every front reading > D_T): state = winner, the node of the Kohonen map (0 .. nodes-1).
# Near zone (some reading <= D_T): state = nodes + code, bit i of code set when sonar i reads <= D_T
# (sonar 0 at -90 deg first). With the default 96-node map there are 224 states: far 0..95, near
# 97..223 (96, code 0, never occurs). Reading rules (NaN, infinities, out of range): docs/SOM.md.
uint8 FAR = 0
uint8 NEAR = 1

Header header                  # stamp and frame_id of the yamabico_rl/SonarArray it was computed from
uint8 zone                     # FAR or NEAR
int16 winner                   # far zone: winning node of the map; near zone: -1
uint8 code                     # near zone: 7-bit occupied code; far zone: 0
uint16 state                   # sonar state, 0 .. state_count - 1
uint16 state_count             # nodes + 128 (224 for the default map)
float32 quantization_distance  # far zone: distance to the winner's weights, in ranges / max_range; near: NaN
uint8 invalid_mask             # bit i: reading i was NaN or negative and was taken as occupied (0 m)
uint8 clamped_mask             # bit i: reading i was +-inf or beyond max_range and was clamped
float32[7] ranges              # [m] the 7 front readings after those rules
