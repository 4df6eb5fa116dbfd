<?xml version="1.0" encoding="UTF-8"?>
<!-- The two-way stop: loaded after intersection.nod.xml, whose nodes it keeps; only C's type changes.
     priority_stop: the approaches of the lower-priority road (W2C, the ego's) have stop signs,
     the higher-priority road (N2C) does not stop. -->
<nodes>
    <node id="C" x="0.0" y="0.0" type="priority_stop"/>
</nodes>
