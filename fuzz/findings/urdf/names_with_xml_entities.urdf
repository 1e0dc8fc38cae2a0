<robot name="r&quot;x"><link name="a&amp;b"/><link name="c"/><joint name="j&lt;" type="fixed"><parent link="a&amp;b"/><child link="c"/></joint></robot>
