<?xml version="1.0" encoding="UTF-8"?>
<!-- Straight through only, lane i to lane i: no turns, no turnarounds. -->
<connections>
    <connection from="W2C" to="C2E" fromLane="0" toLane="0"/>
    <connection from="W2C" to="C2E" fromLane="1" toLane="1"/>
    <connection from="N2C" to="C2S" fromLane="0" toLane="0"/>
    <connection from="N2C" to="C2S" fromLane="1" toLane="1"/>
</connections>
