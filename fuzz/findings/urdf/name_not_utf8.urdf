<robot name="post"><link name="a"/><link name="b"><collision><geometry><box size="1 1 1"/></geometry></collision></link>
<joint name="jcalibî" type="fixed"><parent link="a"/><child link="b"/></joint></robot>
