# The corridor challenge (challenge_corridor.yaml), every way of running it on the same samples:
# vision only (ORB alone, as the paper's ORB-SLAM3), vision with its depth fallback (ICP), the
# paper's degeneracy-switched fusion, tightly coupled fusion (RSSI factors with the APs in the
# graph), and the EKF backend with the paper-mode inputs. 3 seeds.
#
#   ./build/wisp compare config/compare_challenge_corridor.yaml
#   /usr/bin/python3 bench/challenges.py        # every scenario, one table
description: "corridor challenge: vision (ORB) vs vision + depth vs paper fusion vs tight fusion vs EKF"
base: challenge_corridor.yaml
seeds: [1, 2, 3]
variants:
  - name: vision
    set: ["sensors.1.enabled=false", "fusion.mode=all", "sensors.0.loop.wifi_stream=''",
          "sensors.0.icp.enabled=false"]
  - name: vision_depth
    set: ["sensors.1.enabled=false", "fusion.mode=all", "sensors.0.loop.wifi_stream=''"]
  - name: paper
    set: []
  - name: tight
    set: ["fusion.mode=tight", "sensors.1.emit_rssi=true", "estimator.path_loss.estimate=true"]
  - name: ekf
    set: ["estimator={type: ekf}"]
