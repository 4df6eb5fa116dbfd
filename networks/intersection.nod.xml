<?xml version="1.0" encoding="UTF-8"?>
<!-- Nodes of the four-way all-way-stop intersection (DESIGN 2.1). C stays at the origin. -->
<nodes>
    <node id="W" x="-75.0" y="0.0" type="dead_end"/>
    <node id="E" x="75.0" y="0.0" type="dead_end"/>
    <node id="N" x="0.0" y="75.0" type="dead_end"/>
    <node id="S" x="0.0" y="-75.0" type="dead_end"/>
    <node id="C" x="0.0" y="0.0" type="allway_stop"/>
</nodes>
