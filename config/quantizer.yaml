# Node sonar_quantizer (launch/quantizer.launch loads this into its private namespace). The zone
# split: far zone when every front reading D_i > D_T (state = the Kohonen map's winner), near zone
# otherwise (state = nodes + 7-bit code, bit i = sonar i reads <= D_T). docs/SOM.md has the rules
# for a reading exactly at D_T and for NaN, infinite, negative and out-of-range readings.
map_file: ""            # Kohonen map (`./yamabico som train --data exploration.csv --out MAP`); required
expected_nodes: 0       # refuse a map with another node count (96 for the paper's 11 x 224 states); 0 = any
near_threshold: 0.20    # [m] D_T between the far and the near zone (paper: 20 cm)
first_sonar: 0          # ring index of the first of the 7 front sonars (-90 deg); 0..6 on the Yamabico
min_rate: 1.0           # [Hz] a sonar input rate below this is a diagnostics warning
max_rate: 1000.0        # [Hz] a sonar input rate above this is a diagnostics warning
