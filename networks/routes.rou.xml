<?xml version="1.0" encoding="UTF-8"?>
<!-- vTypes and routes of the intersection (DESIGN 2.1). No flows, no vehicles: NPCs are inserted
     through the API by wisemove_sumo's own seeded generator. SUMO still draws at the all-way stop
     (a random millisecond on each approach's arrival time, which breaks ties of equal waiting),
     from a generator that saved states carry: see wisemove_sumo/world/sumo_rng.py.
     Every vType is deterministic (sigma=0, speedDev=0, no jmIgnore*Prob): snapshots reload exactly.
     The NPC vTypes are the driver profiles (wisemove_sumo.world.config.DriverProfile). -->
<routes>
    <!-- Assertive, deterministic non-ego traffic (SUMO_NOTES "Stop signs and aggressive traffic"):
         strong acceleration, short headway, small gaps, impatient, faster than the limit.
         Per-vehicle variation (speedFactor, tau, accel) is drawn by our generator at insertion. -->
    <vType id="aggressive" vClass="passenger" length="4.5" width="1.8" minGap="1.0"
           accel="3.5" decel="6.0" emergencyDecel="9.0" sigma="0" tau="0.6"
           speedFactor="1.2" speedDev="0" impatience="1" jmTimegapMinor="0.3"
           color="0.85,0.85,0.85"/>
    <!-- Careful, deterministic non-ego traffic: long headway, gentle acceleration and braking,
         large gaps, slower than the limit, and a long wait at the all-way stop (jmAllwayStopWait). -->
    <vType id="cautious" vClass="passenger" length="4.5" width="1.8" minGap="2.5"
           accel="1.8" decel="4.5" emergencyDecel="9.0" sigma="0" tau="1.6"
           speedFactor="1.0" speedDev="0" impatience="0" jmAllwayStopWait="3"
           color="0.3,0.6,0.9"/>
    <!-- Reckless, deterministic non-ego traffic: the aggressive driver who runs the all-way stop.
         The world turns off its right-of-way bit (speedMode) and never holds it for the ego. -->
    <vType id="reckless" vClass="passenger" length="4.5" width="1.8" minGap="1.0"
           accel="3.5" decel="6.0" emergencyDecel="9.0" sigma="0" tau="0.6"
           speedFactor="1.2" speedDev="0" impatience="1" jmTimegapMinor="0.3"
           color="0.95,0.55,0.1"/>
    <!-- The ego: placed by moveToXY every step, so SUMO's driver model never moves it.
         speedFactor 2 only lets SUMO accept an insertion above the limit (speeding is the ego's
         choice, caught by `over_speed_limit`). -->
    <vType id="ego" vClass="passenger" length="4.5" width="1.8" minGap="1.0"
           accel="2.0" decel="6.0" sigma="0" speedDev="0" speedFactor="2.0" color="0.9,0.1,0.1"/>
    <route id="h" edges="W2C C2E"/>
    <route id="v" edges="N2C C2S"/>
</routes>
