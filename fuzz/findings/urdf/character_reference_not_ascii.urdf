<robot name="<>ual>p&#x82;l>p<link =t"><link ixzname="a"/>t></robot>
