<?xml version="1.0" encoding="UTF-8"?>
<!-- The two-way stop: loaded after intersection.edg.xml, whose edges it keeps (same geometry, lanes
     and speed); only the crossing road's priority rises above the ego's road (-1, netconvert's default),
     which makes N2C-C2S the priority road and W2C's links stop signs. -->
<edges>
    <edge id="N2C" priority="2"/>
    <edge id="C2S" priority="2"/>
</edges>
