<?xml version="1.0" encoding="UTF-8"?>
<!-- Two one-way roads, two 3.5 m lanes each, centred on the node line; 40 km/h. -->
<edges>
    <edge id="W2C" from="W" to="C" numLanes="2" speed="11.11" width="3.5" spreadType="center"/>
    <edge id="C2E" from="C" to="E" numLanes="2" speed="11.11" width="3.5" spreadType="center"/>
    <edge id="N2C" from="N" to="C" numLanes="2" speed="11.11" width="3.5" spreadType="center"/>
    <edge id="C2S" from="C" to="S" numLanes="2" speed="11.11" width="3.5" spreadType="center"/>
</edges>
