<?xml version="1.0" encoding="UTF-8"?>
<routes xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/routes_file.xsd">
    <vehicle id="veh0" depart="0.00">
        <route edges="left2A2 A2B2 B2top1"/>
    </vehicle>
    <vehicle id="veh1" depart="3.00">
        <route edges="top2C2 C2C1 C1C0 C0B0 B0bottom1"/>
    </vehicle>
    <vehicle id="veh2" depart="6.00">
        <route edges="right0C0 C0bottom2"/>
    </vehicle>
    <vehicle id="veh3" depart="9.00">
        <route edges="bottom2C0 C0C1 C1C2 C2B2 B2top1"/>
    </vehicle>
    <vehicle id="veh4" depart="12.00">
        <route edges="bottom1B0 B0B1 B1B2 B2A2 A2left2"/>
    </vehicle>
    <vehicle id="veh5" depart="15.00">
        <route edges="bottom1B0 B0B1 B1C1 C1right1"/>
    </vehicle>
    <vehicle id="veh6" depart="18.00">
        <route edges="right2C2 C2B2 B2A2 A2A1 A1A0 A0bottom0"/>
    </vehicle>
    <vehicle id="veh7" depart="21.00">
        <route edges="right1C1 C1C0 C0bottom2"/>
    </vehicle>
    <vehicle id="veh8" depart="24.00">
        <route edges="bottom1B0 B0A0 A0bottom0"/>
    </vehicle>
    <vehicle id="veh9" depart="27.00">
        <route edges="right0C0 C0B0 B0A0 A0bottom0"/>
    </vehicle>
    <vehicle id="veh10" depart="30.00">
        <route edges="bottom2C0 C0C1 C1B1 B1A1 A1left1"/>
    </vehicle>
    <vehicle id="veh11" depart="33.00">
        <route edges="bottom0A0 A0B0 B0bottom1"/>
    </vehicle>
    <vehicle id="veh12" depart="36.00">
        <route edges="left2A2 A2B2 B2C2 C2right2"/>
    </vehicle>
    <vehicle id="veh13" depart="39.00">
        <route edges="right0C0 C0bottom2"/>
    </vehicle>
    <vehicle id="veh14" depart="42.00">
        <route edges="left2A2 A2B2 B2C2 C2C1 C1C0 C0bottom2"/>
    </vehicle>
    <vehicle id="veh15" depart="45.00">
        <route edges="top1B2 B2B1 B1B0 B0C0 C0right0"/>
    </vehicle>
    <vehicle id="veh16" depart="48.00">
        <route edges="left0A0 A0A1 A1left1"/>
    </vehicle>
    <vehicle id="veh17" depart="51.00">
        <route edges="left0A0 A0bottom0"/>
    </vehicle>
    <vehicle id="veh18" depart="54.00">
        <route edges="top1B2 B2A2 A2top0"/>
    </vehicle>
    <vehicle id="veh19" depart="57.00">
        <route edges="top2C2 C2right2"/>
    </vehicle>
    <vehicle id="veh20" depart="60.00">
        <route edges="A2B2 B2B1 B1A1 A1left1"/>
    </vehicle>
    <vehicle id="veh21" depart="63.00">
        <route edges="top1B2 B2B1 B1B0 B0bottom1"/>
    </vehicle>
    <vehicle id="veh22" depart="66.00">
        <route edges="top2C2 C2B2 B2A2 A2top0"/>
    </vehicle>
    <vehicle id="veh23" depart="69.00">
        <route edges="bottom0A0 A0B0 B0C0 C0bottom2"/>
    </vehicle>
    <vehicle id="veh24" depart="72.00">
        <route edges="top0A2 A2left2"/>
    </vehicle>
    <vehicle id="veh25" depart="75.00">
        <route edges="bottom1B0 B0B1 B1B2 B2A2 A2left2"/>
    </vehicle>
    <vehicle id="veh26" depart="78.00">
        <route edges="top2C2 C2C1 C1right1"/>
    </vehicle>
    <vehicle id="veh27" depart="81.00">
        <route edges="bottom1B0 B0B1 B1A1 A1left1"/>
    </vehicle>
    <vehicle id="veh28" depart="84.00">
        <route edges="bottom1B0 B0A0 A0bottom0"/>
    </vehicle>
    <vehicle id="veh29" depart="87.00">
        <route edges="top0A2 A2A1 A1left1"/>
    </vehicle>
    <vehicle id="veh30" depart="90.00">
        <route edges="right0C0 C0B0 B0bottom1"/>
    </vehicle>
    <vehicle id="veh31" depart="93.00">
        <route edges="bottom2C0 C0right0"/>
    </vehicle>
    <vehicle id="veh32" depart="96.00">
        <route edges="bottom1B0 B0C0 C0bottom2"/>
    </vehicle>
    <vehicle id="veh33" depart="99.00">
        <route edges="bottom2C0 C0C1 C1C2 C2B2 B2A2 A2left2"/>
    </vehicle>
    <vehicle id="veh34" depart="102.00">
        <route edges="top2C2 C2C1 C1right1"/>
    </vehicle>
    <vehicle id="veh35" depart="105.00">
        <route edges="left0A0 A0A1 A1A2 A2B2 B2C2 C2right2"/>
    </vehicle>
    <vehicle id="veh36" depart="108.00">
        <route edges="bottom2C0 C0B0 B0A0 A0A1 A1A2 A2top0"/>
    </vehicle>
    <vehicle id="veh37" depart="111.00">
        <route edges="top1B2 B2B1 B1B0 B0C0 C0bottom2"/>
    </vehicle>
    <vehicle id="veh38" depart="114.00">
        <route edges="bottom1B0 B0B1 B1B2 B2C2 C2top2"/>
    </vehicle>
    <vehicle id="veh39" depart="117.00">
        <route edges="bottom2C0 C0C1 C1C2 C2B2 B2A2 A2left2"/>
    </vehicle>
    <vehicle id="veh40" depart="120.00">
        <route edges="top0A2 A2left2"/>
    </vehicle>
    <vehicle id="veh41" depart="123.00">
        <route edges="left0A0 A0bottom0"/>
    </vehicle>
    <vehicle id="veh42" depart="126.00">
        <route edges="bottom1B0 B0B1 B1B2 B2top1"/>
    </vehicle>
    <vehicle id="veh43" depart="129.00">
        <route edges="left1A1 A1B1 B1B0 B0bottom1"/>
    </vehicle>
    <vehicle id="veh44" depart="132.00">
        <route edges="top2C2 C2C1 C1C0 C0B0 B0bottom1"/>
    </vehicle>
    <vehicle id="veh45" depart="135.00">
        <route edges="right0C0 C0C1 C1C2 C2right2"/>
    </vehicle>
    <vehicle id="veh46" depart="138.00">
        <route edges="bottom2C0 C0B0 B0A0 A0left0"/>
    </vehicle>
    <vehicle id="veh47" depart="141.00">
        <route edges="top1B2 B2B1 B1C1 C1right1"/>
    </vehicle>
    <vehicle id="veh48" depart="144.00">
        <route edges="bottom2C0 C0C1 C1B1 B1A1 A1left1"/>
    </vehicle>
    <vehicle id="veh49" depart="147.00">
        <route edges="right2C2 C2top2"/>
    </vehicle>
    <vehicle id="veh50" depart="150.00">
        <route edges="bottom2C0 C0C1 C1C2 C2top2"/>
    </vehicle>
    <vehicle id="veh51" depart="153.00">
        <route edges="top1B2 B2B1 B1B0 B0C0 C0bottom2"/>
    </vehicle>
    <vehicle id="veh52" depart="156.00">
        <route edges="left2A2 A2A1 A1A0 A0left0"/>
    </vehicle>
    <vehicle id="veh53" depart="159.00">
        <route edges="bottom0A0 A0A1 A1B1 B1C1 C1C2 C2top2"/>
    </vehicle>
    <vehicle id="veh54" depart="162.00">
        <route edges="bottom2C0 C0right0"/>
    </vehicle>
    <vehicle id="veh55" depart="165.00">
        <route edges="left0A0 A0B0 B0C0 C0C1 C1right1"/>
    </vehicle>
    <vehicle id="veh56" depart="168.00">
        <route edges="right1C1 C1B1 B1A1 A1A2 A2left2"/>
    </vehicle>
    <vehicle id="veh57" depart="171.00">
        <route edges="bottom2C0 C0right0"/>
    </vehicle>
    <vehicle id="veh58" depart="174.00">
        <route edges="bottom0A0 A0A1 A1left1"/>
    </vehicle>
    <vehicle id="veh59" depart="177.00">
        <route edges="right0C0 C0C1 C1C2 C2right2"/>
    </vehicle>
    <vehicle id="veh60" depart="180.00">
        <route edges="right1C1 C1B1 B1A1 A1A2 A2left2"/>
    </vehicle>
    <vehicle id="veh61" depart="183.00">
        <route edges="top2C2 C2C1 C1B1 B1A1 A1left1"/>
    </vehicle>
    <vehicle id="veh62" depart="186.00">
        <route edges="bottom0A0 A0A1 A1A2 A2left2"/>
    </vehicle>
    <vehicle id="veh63" depart="189.00">
        <route edges="left2A2 A2A1 A1A0 A0bottom0"/>
    </vehicle>
    <vehicle id="veh64" depart="192.00">
        <route edges="bottom2C0 C0B0 B0A0 A0A1 A1A2 A2top0"/>
    </vehicle>
    <vehicle id="veh65" depart="195.00">
        <route edges="right0C0 C0B0 B0A0 A0left0"/>
    </vehicle>
    <vehicle id="veh66" depart="198.00">
        <route edges="left1A1 A1B1 B1C1 C1C2 C2right2"/>
    </vehicle>
    <vehicle id="veh67" depart="201.00">
        <route edges="top2C2 C2C1 C1C0 C0bottom2"/>
    </vehicle>
    <vehicle id="veh68" depart="204.00">
        <route edges="right2C2 C2C1 C1C0 C0bottom2"/>
    </vehicle>
    <vehicle id="veh69" depart="207.00">
        <route edges="bottom1B0 B0A0 A0bottom0"/>
    </vehicle>
    <vehicle id="veh70" depart="210.00">
        <route edges="bottom0A0 A0A1 A1A2 A2B2 B2C2 C2right2"/>
    </vehicle>
    <vehicle id="veh71" depart="213.00">
        <route edges="right2C2 C2top2"/>
    </vehicle>
    <vehicle id="veh72" depart="216.00">
        <route edges="bottom0A0 A0B0 B0C0 C0bottom2"/>
    </vehicle>
    <vehicle id="veh73" depart="219.00">
        <route edges="left2A2 A2B2 B2B1 B1B0 B0C0 C0right0"/>
    </vehicle>
    <vehicle id="veh74" depart="222.00">
        <route edges="left0A0 A0B0 B0C0 C0C1 C1C2 C2top2"/>
    </vehicle>
    <vehicle id="veh75" depart="225.00">
        <route edges="bottom0A0 A0A1 A1A2 A2B2 B2top1"/>
    </vehicle>
    <vehicle id="veh76" depart="228.00">
        <route edges="right2C2 C2C1 C1C0 C0right0"/>
    </vehicle>
    <vehicle id="veh77" depart="231.00">
        <route edges="top0A2 A2B2 B2C2 C2right2"/>
    </vehicle>
    <vehicle id="veh78" depart="234.00">
        <route edges="left1A1 A1B1 B1C1 C1C0 C0right0"/>
    </vehicle>
    <vehicle id="veh79" depart="237.00">
        <route edges="top1B2 B2C2 C2right2"/>
    </vehicle>
    <vehicle id="veh80" depart="240.00">
        <route edges="left1A1 A1B1 B1C1 C1right1"/>
    </vehicle>
    <vehicle id="veh81" depart="243.00">
        <route edges="right1C1 C1B1 B1A1 A1A2 A2top0"/>
    </vehicle>
    <vehicle id="veh82" depart="246.00">
        <route edges="right0C0 C0bottom2"/>
    </vehicle>
    <vehicle id="veh83" depart="249.00">
        <route edges="bottom0A0 A0B0 B0C0 C0bottom2"/>
    </vehicle>
    <vehicle id="veh84" depart="252.00">
        <route edges="top2C2 C2right2"/>
    </vehicle>
    <vehicle id="veh85" depart="255.00">
        <route edges="right2C2 C2B2 B2A2 A2top0"/>
    </vehicle>
    <vehicle id="veh86" depart="258.00">
        <route edges="right2C2 C2B2 B2top1"/>
    </vehicle>
    <vehicle id="veh87" depart="261.00">
        <route edges="left2A2 A2B2 B2C2 C2right2"/>
    </vehicle>
    <vehicle id="veh88" depart="264.00">
        <route edges="bottom0A0 A0A1 A1B1 B1C1 C1C0"/>
    </vehicle>
    <vehicle id="veh89" depart="267.00">
        <route edges="bottom0A0 A0B0 B0C0 C0bottom2"/>
    </vehicle>
    <vehicle id="veh90" depart="270.00">
        <route edges="left2A2 A2A1 A1left1"/>
    </vehicle>
    <vehicle id="veh91" depart="273.00">
        <route edges="right2C2 C2B2 B2B1 B1B0 B0bottom1"/>
    </vehicle>
    <vehicle id="veh92" depart="276.00">
        <route edges="right1C1 C1C2 C2top2"/>
    </vehicle>
    <vehicle id="veh93" depart="279.00">
        <route edges="left0A0 A0bottom0"/>
    </vehicle>
    <vehicle id="veh94" depart="282.00">
        <route edges="left0A0 A0B0 B0C0 C0right0"/>
    </vehicle>
    <vehicle id="veh95" depart="285.00">
        <route edges="bottom2C0 C0C1 C1B1 B1A1 A1left1"/>
    </vehicle>
    <vehicle id="veh96" depart="288.00">
        <route edges="top1B2 B2B1 B1B0 B0C0 C0bottom2"/>
    </vehicle>
    <vehicle id="veh97" depart="291.00">
        <route edges="left2A2 A2B2 B2C2 C2right2"/>
    </vehicle>
    <vehicle id="veh98" depart="294.00">
        <route edges="left0A0 A0B0 B0C0 C0bottom2"/>
    </vehicle>
    <vehicle id="veh99" depart="297.00">
        <route edges="bottom2C0 C0B0 B0bottom1"/>
    </vehicle>
    <vehicle id="veh100" depart="300.00">
        <route edges="top0A2 A2B2 B2C2 C2right2"/>
    </vehicle>
    <vehicle id="veh101" depart="303.00">
        <route edges="top1B2 B2A2 A2top0"/>
    </vehicle>
    <vehicle id="veh102" depart="306.00">
        <route edges="right0C0 C0B0 B0B1 B1B2 B2A2 A2left2"/>
    </vehicle>
    <vehicle id="veh103" depart="309.00">
        <route edges="top1B2 B2C2 C2right2"/>
    </vehicle>
    <vehicle id="veh104" depart="312.00">
        <route edges="right2C2 C2top2"/>
    </vehicle>
    <vehicle id="veh105" depart="315.00">
        <route edges="left0A0 A0A1 A1left1"/>
    </vehicle>
    <vehicle id="veh106" depart="318.00">
        <route edges="bottom2C0 C0B0 B0A0 A0A1 A1A2 A2top0"/>
    </vehicle>
    <vehicle id="veh107" depart="321.00">
        <route edges="right1C1 C1B1 B1B0 B0bottom1"/>
    </vehicle>
    <vehicle id="veh108" depart="324.00">
        <route edges="left0A0 A0A1 A1A2 A2B2 B2C2 C2right2"/>
    </vehicle>
    <vehicle id="veh109" depart="327.00">
        <route edges="top2C2 C2C1 C1C0 C0B0 B0bottom1"/>
    </vehicle>
    <vehicle id="veh110" depart="330.00">
        <route edges="top1B2 B2B1 B1B0 B0A0 A0bottom0"/>
    </vehicle>
    <vehicle id="veh111" depart="333.00">
        <route edges="right2C2 C2B2 B2top1"/>
    </vehicle>
    <vehicle id="veh112" depart="336.00">
        <route edges="left0A0 A0B0 B0C0 C0C1 C1right1"/>
    </vehicle>
    <vehicle id="veh113" depart="339.00">
        <route edges="bottom0A0 A0left0"/>
    </vehicle>
    <vehicle id="veh114" depart="342.00">
        <route edges="left2A2 A2A1 A1A0 A0bottom0"/>
    </vehicle>
    <vehicle id="veh115" depart="345.00">
        <route edges="top0A2 A2A1 A1left1"/>
    </vehicle>
    <vehicle id="veh116" depart="348.00">
        <route edges="bottom1B0 B0A0 A0bottom0"/>
    </vehicle>
    <vehicle id="veh117" depart="351.00">
        <route edges="right1C1 C1B1 B1B0 B0bottom1"/>
    </vehicle>
    <vehicle id="veh118" depart="354.00">
        <route edges="right1C1 C1C0 C0bottom2"/>
    </vehicle>
    <vehicle id="veh119" depart="357.00">
        <route edges="top0A2 A2B2 B2C2 C2top2"/>
    </vehicle>
    <vehicle id="veh120" depart="360.00">
        <route edges="right2C2 C2B2 B2A2 A2A1 A1left1"/>
    </vehicle>
    <vehicle id="veh121" depart="363.00">
        <route edges="left2A2 A2A1 A1left1"/>
    </vehicle>
    <vehicle id="veh122" depart="366.00">
        <route edges="bottom0A0 A0B0 B0bottom1"/>
    </vehicle>
    <vehicle id="veh123" depart="369.00">
        <route edges="right2C2 C2B2 B2A2 A2A1 A1left1"/>
    </vehicle>
    <vehicle id="veh124" depart="372.00">
        <route edges="left0A0 A0A1 A1A2 A2top0"/>
    </vehicle>
    <vehicle id="veh125" depart="375.00">
        <route edges="right2C2 C2B2 B2top1"/>
    </vehicle>
    <vehicle id="veh126" depart="378.00">
        <route edges="left1A1 A1B1 B1C1 C1right1"/>
    </vehicle>
    <vehicle id="veh127" depart="381.00">
        <route edges="top1B2 B2B1 B1B0 B0A0 A0left0"/>
    </vehicle>
    <vehicle id="veh128" depart="384.00">
        <route edges="top2C2 C2C1 C1C0 C0right0"/>
    </vehicle>
    <vehicle id="veh129" depart="387.00">
        <route edges="right1C1 C1C2 C2right2"/>
    </vehicle>
    <vehicle id="veh130" depart="390.00">
        <route edges="left1A1 A1B1 B1B2 B2top1"/>
    </vehicle>
    <vehicle id="veh131" depart="393.00">
        <route edges="top1B2 B2B1 B1C1 C1right1"/>
    </vehicle>
    <vehicle id="veh132" depart="396.00">
        <route edges="top2C2 C2C1 C1C0 C0B0 B0bottom1"/>
    </vehicle>
    <vehicle id="veh133" depart="399.00">
        <route edges="right1C1 C1B1 B1A1 A1left1"/>
    </vehicle>
    <vehicle id="veh134" depart="402.00">
        <route edges="right2C2 C2C1 C1right1"/>
    </vehicle>
    <vehicle id="veh135" depart="405.00">
        <route edges="right1C1 C1C0 C0right0"/>
    </vehicle>
    <vehicle id="veh136" depart="408.00">
        <route edges="bottom2C0 C0C1 C1C2 C2right2"/>
    </vehicle>
    <vehicle id="veh137" depart="411.00">
        <route edges="right0C0 C0C1 C1right1"/>
    </vehicle>
    <vehicle id="veh138" depart="414.00">
        <route edges="left0A0 A0A1 A1A2 A2B2 B2C2 C2right2"/>
    </vehicle>
    <vehicle id="veh139" depart="417.00">
        <route edges="top1B2 B2A2 A2top0"/>
    </vehicle>
    <vehicle id="veh140" depart="420.00">
        <route edges="bottom0A0 A0B0 B0bottom1"/>
    </vehicle>
    <vehicle id="veh141" depart="423.00">
        <route edges="right0C0 C0C1 C1right1"/>
    </vehicle>
    <vehicle id="veh142" depart="426.00">
        <route edges="left2A2 A2A1 A1A0 A0bottom0"/>
    </vehicle>
    <vehicle id="veh143" depart="429.00">
        <route edges="top0A2 A2A1 A1A0 A0bottom0"/>
    </vehicle>
    <vehicle id="veh144" depart="432.00">
        <route edges="top0A2 A2A1 A1left1"/>
    </vehicle>
    <vehicle id="veh145" depart="435.00">
        <route edges="left1A1 A1B1 B1C1 C1right1"/>
    </vehicle>
    <vehicle id="veh146" depart="438.00">
        <route edges="bottom1B0 B0A0 A0left0"/>
    </vehicle>
    <vehicle id="veh147" depart="441.00">
        <route edges="top1B2 B2B1 B1B0 B0C0 C0right0"/>
    </vehicle>
    <vehicle id="veh148" depart="444.00">
        <route edges="top2C2 C2C1 C1C0 C0B0 B0bottom1"/>
    </vehicle>
    <vehicle id="veh149" depart="447.00">
        <route edges="top2C2 C2C1 C1C0 C0B0 B0A0 A0left0"/>
    </vehicle>
    <vehicle id="veh150" depart="450.00">
        <route edges="bottom2C0 C0C1 C1C2 C2B2 B2top1"/>
    </vehicle>
    <vehicle id="veh151" depart="453.00">
        <route edges="left0A0 A0B0 B0C0 C0right0"/>
    </vehicle>
    <vehicle id="veh152" depart="456.00">
        <route edges="right1C1 C1B1 B1B2 B2top1"/>
    </vehicle>
    <vehicle id="veh153" depart="459.00">
        <route edges="left0A0 A0A1 A1A2 A2top0"/>
    </vehicle>
    <vehicle id="veh154" depart="462.00">
        <route edges="top1B2 B2C2 C2right2"/>
    </vehicle>
    <vehicle id="veh155" depart="465.00">
        <route edges="bottom2C0 C0C1 C1C2 C2right2"/>
    </vehicle>
    <vehicle id="veh156" depart="468.00">
        <route edges="top2C2 C2B2 B2top1"/>
    </vehicle>
    <vehicle id="veh157" depart="471.00">
        <route edges="right0C0 C0B0 B0A0 A0A1 A1left1"/>
    </vehicle>
    <vehicle id="veh158" depart="474.00">
        <route edges="right0C0 C0B0 B0B1 B1B2 B2top1"/>
    </vehicle>
    <vehicle id="veh159" depart="477.00">
        <route edges="right1C1 C1B1 B1A1 A1A0 A0bottom0"/>
    </vehicle>
    <vehicle id="veh160" depart="480.00">
        <route edges="top2C2 C2B2 B2top1"/>
    </vehicle>
    <vehicle id="veh161" depart="483.00">
        <route edges="left1A1 A1B1 B1C1 C1right1"/>
    </vehicle>
    <vehicle id="veh162" depart="486.00">
        <route edges="right0C0 C0B0 B0bottom1"/>
    </vehicle>
    <vehicle id="veh163" depart="489.00">
        <route edges="right2C2 C2B2 B2A2 A2A1 A1A0 A0bottom0"/>
    </vehicle>
    <vehicle id="veh164" depart="492.00">
        <route edges="right0C0 C0B0 B0A0 A0A1 A1A2 A2top0"/>
    </vehicle>
    <vehicle id="veh165" depart="495.00">
        <route edges="left0A0 A0B0 B0bottom1"/>
    </vehicle>
    <vehicle id="veh166" depart="498.00">
        <route edges="top0A2 A2B2 B2C2 C2right2"/>
    </vehicle>
    <vehicle id="veh167" depart="501.00">
        <route edges="top2C2 C2C1 C1C0 C0B0 B0A0 A0left0"/>
    </vehicle>
    <vehicle id="veh168" depart="504.00">
        <route edges="top0A2 A2A1 A1A0 A0bottom0"/>
    </vehicle>
    <vehicle id="veh169" depart="507.00">
        <route edges="bottom2C0 C0C1 C1B1 B1A1 A1left1"/>
    </vehicle>
    <vehicle id="veh170" depart="510.00">
        <route edges="right2C2 C2B2 B2A2 A2left2"/>
    </vehicle>
    <vehicle id="veh171" depart="513.00">
        <route edges="left1A1 A1B1 B1C1 C1C0 C0bottom2"/>
    </vehicle>
    <vehicle id="veh172" depart="516.00">
        <route edges="bottom1B0 B0C0 C0right0"/>
    </vehicle>
    <vehicle id="veh173" depart="519.00">
        <route edges="bottom1B0 B0B1 B1B2 B2top1"/>
    </vehicle>
    <vehicle id="veh174" depart="522.00">
        <route edges="bottom2C0 C0C1 C1B1 B1A1 A1left1"/>
    </vehicle>
    <vehicle id="veh175" depart="525.00">
        <route edges="right0C0 C0B0 B0bottom1"/>
    </vehicle>
    <vehicle id="veh176" depart="528.00">
        <route edges="left1A1 A1A2 A2top0"/>
    </vehicle>
    <vehicle id="veh177" depart="531.00">
        <route edges="right0C0 C0B0 B0A0 A0left0"/>
    </vehicle>
    <vehicle id="veh178" depart="534.00">
        <route edges="right1C1 C1B1 B1B2 B2top1"/>
    </vehicle>
    <vehicle id="veh179" depart="537.00">
        <route edges="top1B2 B2B1 B1B0 B0C0 C0bottom2"/>
    </vehicle>
    <vehicle id="veh180" depart="540.00">
        <route edges="top1B2 B2B1 B1A1 A1left1"/>
    </vehicle>
    <vehicle id="veh181" depart="543.00">
        <route edges="right2C2 C2C1 C1right1"/>
    </vehicle>
    <vehicle id="veh182" depart="546.00">
        <route edges="top1B2 B2A2 A2left2"/>
    </vehicle>
    <vehicle id="veh183" depart="549.00">
        <route edges="left0A0 A0B0 B0C0 C0C1 C1C2 C2top2"/>
    </vehicle>
    <vehicle id="veh184" depart="552.00">
        <route edges="bottom2C0 C0C1 C1C2 C2top2"/>
    </vehicle>
    <vehicle id="veh185" depart="555.00">
        <route edges="top1B2 B2B1 B1B0 B0A0 A0left0"/>
    </vehicle>
    <vehicle id="veh186" depart="558.00">
        <route edges="bottom2C0 C0right0"/>
    </vehicle>
    <vehicle id="veh187" depart="561.00">
        <route edges="top0A2 A2A1 A1A0 A0B0 B0bottom1"/>
    </vehicle>
    <vehicle id="veh188" depart="564.00">
        <route edges="top0A2 A2A1 A1A0 A0left0"/>
    </vehicle>
    <vehicle id="veh189" depart="567.00">
        <route edges="left1A1 A1B1 B1C1 C1C0 C0right0"/>
    </vehicle>
    <vehicle id="veh190" depart="570.00">
        <route edges="bottom0A0 A0A1 A1left1"/>
    </vehicle>
    <vehicle id="veh191" depart="573.00">
        <route edges="top2C2 C2C1 C1C0 C0B0 B0A0 A0left0"/>
    </vehicle>
    <vehicle id="veh192" depart="576.00">
        <route edges="right0C0 C0C1 C1right1"/>
    </vehicle>
    <vehicle id="veh193" depart="579.00">
        <route edges="bottom2C0 C0B0 B0A0 A0bottom0"/>
    </vehicle>
    <vehicle id="veh194" depart="582.00">
        <route edges="bottom1B0 B0A0 A0bottom0"/>
    </vehicle>
    <vehicle id="veh195" depart="585.00">
        <route edges="right0C0 C0B0 B0B1 B1B2 B2top1"/>
    </vehicle>
    <vehicle id="veh196" depart="588.00">
        <route edges="right0C0 C0B0 B0A0 A0left0"/>
    </vehicle>
    <vehicle id="veh197" depart="591.00">
        <route edges="bottom2C0 C0C1 C1B1 B1A1 A1left1"/>
    </vehicle>
    <vehicle id="veh198" depart="594.00">
        <route edges="top1B2 B2C2 C2top2"/>
    </vehicle>
    <vehicle id="veh199" depart="597.00">
        <route edges="top2C2 C2C1 C1C0 C0B0 B0A0 A0left0"/>
    </vehicle>
    <vehicle id="veh200" depart="600.00">
        <route edges="bottom0A0 A0A1 A1B1 B1C1 C1C2 C2top2"/>
    </vehicle>
    <vehicle id="veh201" depart="603.00">
        <route edges="left2A2 A2B2 B2C2 C2C1 C1right1"/>
    </vehicle>
    <vehicle id="veh202" depart="606.00">
        <route edges="left0A0 A0B0 B0bottom1"/>
    </vehicle>
    <vehicle id="veh203" depart="609.00">
        <route edges="right0C0 C0B0 B0bottom1"/>
    </vehicle>
    <vehicle id="veh204" depart="612.00">
        <route edges="right1C1 C1B1 B1A1 A1A0 A0bottom0"/>
    </vehicle>
    <vehicle id="veh205" depart="615.00">
        <route edges="bottom2C0 C0B0 B0bottom1"/>
    </vehicle>
    <vehicle id="veh206" depart="618.00">
        <route edges="right2C2 C2B2 B2A2 A2top0"/>
    </vehicle>
    <vehicle id="veh207" depart="621.00">
        <route edges="bottom2C0 C0B0 B0A0 A0left0"/>
    </vehicle>
    <vehicle id="veh208" depart="624.00">
        <route edges="right0C0 C0B0 B0A0 A0bottom0"/>
    </vehicle>
    <vehicle id="veh209" depart="627.00">
        <route edges="top1B2 B2B1 B1C1 C1right1"/>
    </vehicle>
    <vehicle id="veh210" depart="630.00">
        <route edges="right1C1 C1B1 B1A1 A1A2 A2top0"/>
    </vehicle>
    <vehicle id="veh211" depart="633.00">
        <route edges="right1C1 C1B1 B1B2 B2top1"/>
    </vehicle>
    <vehicle id="veh212" depart="636.00">
        <route edges="top2C2 C2C1 C1right1"/>
    </vehicle>
    <vehicle id="veh213" depart="639.00">
        <route edges="left0A0 A0A1 A1A2 A2B2 B2C2 C2right2"/>
    </vehicle>
    <vehicle id="veh214" depart="642.00">
        <route edges="right2C2 C2C1 C1right1"/>
    </vehicle>
    <vehicle id="veh215" depart="645.00">
        <route edges="top1B2 B2C2 C2right2"/>
    </vehicle>
    <vehicle id="veh216" depart="648.00">
        <route edges="right2C2 C2C1 C1right1"/>
    </vehicle>
    <vehicle id="veh217" depart="651.00">
        <route edges="right2C2 C2B2 B2A2 A2A1 A1A0 A0bottom0"/>
    </vehicle>
    <vehicle id="veh218" depart="654.00">
        <route edges="left1A1 A1B1 B1B0 B0bottom1"/>
    </vehicle>
    <vehicle id="veh219" depart="657.00">
        <route edges="bottom0A0 A0A1 A1A2 A2top0"/>
    </vehicle>
    <vehicle id="veh220" depart="660.00">
        <route edges="right1C1 C1C0 C0bottom2"/>
    </vehicle>
    <vehicle id="veh221" depart="663.00">
        <route edges="bottom2C0 C0C1 C1C2 C2top2"/>
    </vehicle>
    <vehicle id="veh222" depart="666.00">
        <route edges="right1C1 C1B1 B1A1 A1A2 A2top0"/>
    </vehicle>
    <vehicle id="veh223" depart="669.00">
        <route edges="right1C1 C1B1 B1B2 B2top1"/>
    </vehicle>
    <vehicle id="veh224" depart="672.00">
        <route edges="right0C0 C0B0 B0A0 A0A1 A1A2 A2top0"/>
    </vehicle>
    <vehicle id="veh225" depart="675.00">
        <route edges="top2C2 C2C1 C1C0 C0bottom2"/>
    </vehicle>
    <vehicle id="veh226" depart="678.00">
        <route edges="right2C2 C2C1 C1right1"/>
    </vehicle>
    <vehicle id="veh227" depart="681.00">
        <route edges="top2C2 C2C1 C1B1 B1A1 A1A0 A0bottom0"/>
    </vehicle>
    <vehicle id="veh228" depart="684.00">
        <route edges="right1C1 C1C0 C0right0"/>
    </vehicle>
    <vehicle id="veh229" depart="687.00">
        <route edges="left0A0 A0A1 A1A2 A2top0"/>
    </vehicle>
    <vehicle id="veh230" depart="690.00">
        <route edges="bottom0A0 A0A1 A1left1"/>
    </vehicle>
    <vehicle id="veh231" depart="693.00">
        <route edges="left1A1 A1A0 A0left0"/>
    </vehicle>
    <vehicle id="veh232" depart="696.00">
        <route edges="bottom2C0 C0C1 C1C2 C2right2"/>
    </vehicle>
    <vehicle id="veh233" depart="699.00">
        <route edges="right0C0 C0B0 B0B1 B1B2 B2top1"/>
    </vehicle>
    <vehicle id="veh234" depart="702.00">
        <route edges="top2C2 C2B2 B2top1"/>
    </vehicle>
    <vehicle id="veh235" depart="705.00">
        <route edges="top2C2 C2C1 C1C0 C0bottom2"/>
    </vehicle>
    <vehicle id="veh236" depart="708.00">
        <route edges="top0A2 A2A1 A1A0 A0bottom0"/>
    </vehicle>
    <vehicle id="veh237" depart="711.00">
        <route edges="bottom0A0 A0A1 A1B1 B1C1 C1C2 C2top2"/>
    </vehicle>
    <vehicle id="veh238" depart="714.00">
        <route edges="bottom2C0 C0B0 B0bottom1"/>
    </vehicle>
    <vehicle id="veh239" depart="717.00">
        <route edges="right1C1 C1B1 B1A1 A1A0 A0bottom0"/>
    </vehicle>
    <vehicle id="veh240" depart="720.00">
        <route edges="top2C2 C2C1 C1C0 C0B0 B0bottom1"/>
    </vehicle>
    <vehicle id="veh241" depart="723.00">
        <route edges="right0C0 C0bottom2"/>
    </vehicle>
    <vehicle id="veh242" depart="726.00">
        <route edges="left1A1 A1A2 A2left2"/>
    </vehicle>
    <vehicle id="veh243" depart="729.00">
        <route edges="right1C1 C1B1 B1B2 B2top1"/>
    </vehicle>
    <vehicle id="veh244" depart="732.00">
        <route edges="left0A0 A0B0 B0C0 C0right0"/>
    </vehicle>
    <vehicle id="veh245" depart="735.00">
        <route edges="left0A0 A0bottom0"/>
    </vehicle>
    <vehicle id="veh246" depart="738.00">
        <route edges="bottom2C0 C0B0 B0A0 A0bottom0"/>
    </vehicle>
    <vehicle id="veh247" depart="741.00">
        <route edges="bottom1B0 B0B1 B1C1 C1right1"/>
    </vehicle>
    <vehicle id="veh248" depart="744.00">
        <route edges="left1A1 A1B1 B1C1 C1C2 C2right2"/>
    </vehicle>
    <vehicle id="veh249" depart="747.00">
        <route edges="right2C2 C2B2 B2A2 A2A1 A1A0 A0bottom0"/>
    </vehicle>
    <vehicle id="veh250" depart="750.00">
        <route edges="bottom0A0 A0A1 A1A2 A2B2 B2C2 C2right2"/>
    </vehicle>
    <vehicle id="veh251" depart="753.00">
        <route edges="left2A2 A2B2 B2B1 B1B0 B0bottom1"/>
    </vehicle>
    <vehicle id="veh252" depart="756.00">
        <route edges="top2C2 C2C1 C1B1 B1A1 A1left1"/>
    </vehicle>
    <vehicle id="veh253" depart="759.00">
        <route edges="right0C0 C0C1 C1C2 C2top2"/>
    </vehicle>
    <vehicle id="veh254" depart="762.00">
        <route edges="right2C2 C2B2 B2B1 B1B0 B0bottom1"/>
    </vehicle>
    <vehicle id="veh255" depart="765.00">
        <route edges="top2C2 C2C1 C1right1"/>
    </vehicle>
    <vehicle id="veh256" depart="768.00">
        <route edges="right1C1 C1B1 B1A1 A1A0 A0left0"/>
    </vehicle>
    <vehicle id="veh257" depart="771.00">
        <route edges="right1C1 C1B1 B1B0 B0bottom1"/>
    </vehicle>
    <vehicle id="veh258" depart="774.00">
        <route edges="bottom2C0 C0B0 B0A0 A0bottom0"/>
    </vehicle>
    <vehicle id="veh259" depart="777.00">
        <route edges="right0C0 C0B0 B0A0 A0left0"/>
    </vehicle>
    <vehicle id="veh260" depart="780.00">
        <route edges="left2A2 A2B2 B2B1 B1B0 B0C0 C0right0"/>
    </vehicle>
    <vehicle id="veh261" depart="783.00">
        <route edges="right0C0 C0B0 B0bottom1"/>
    </vehicle>
    <vehicle id="veh262" depart="786.00">
        <route edges="top0A2 A2B2 B2top1"/>
    </vehicle>
    <vehicle id="veh263" depart="789.00">
        <route edges="right2C2 C2B2 B2A2 A2A1 A1left1"/>
    </vehicle>
    <vehicle id="veh264" depart="792.00">
        <route edges="bottom1B0 B0B1 B1B2 B2C2 C2right2"/>
    </vehicle>
    <vehicle id="veh265" depart="795.00">
        <route edges="top0A2 A2B2 B2C2 C2C1 C1C0 C0bottom2"/>
    </vehicle>
    <vehicle id="veh266" depart="798.00">
        <route edges="left1A1 A1A2 A2left2"/>
    </vehicle>
    <vehicle id="veh267" depart="801.00">
        <route edges="right2C2 C2B2 B2top1"/>
    </vehicle>
    <vehicle id="veh268" depart="804.00">
        <route edges="right1C1 C1C0 C0bottom2"/>
    </vehicle>
    <vehicle id="veh269" depart="807.00">
        <route edges="top0A2 A2A1 A1left1"/>
    </vehicle>
    <vehicle id="veh270" depart="810.00">
        <route edges="bottom2C0 C0C1 C1C2 C2top2"/>
    </vehicle>
    <vehicle id="veh271" depart="813.00">
        <route edges="top1B2 B2C2 C2right2"/>
    </vehicle>
    <vehicle id="veh272" depart="816.00">
        <route edges="left0A0 A0B0 B0bottom1"/>
    </vehicle>
    <vehicle id="veh273" depart="819.00">
        <route edges="right1C1 C1B1 B1A1 A1A0 A0left0"/>
    </vehicle>
    <vehicle id="veh274" depart="822.00">
        <route edges="right0C0 C0B0 B0A0 A0bottom0"/>
    </vehicle>
    <vehicle id="veh275" depart="825.00">
        <route edges="bottom1B0 B0C0 C0right0"/>
    </vehicle>
    <vehicle id="veh276" depart="828.00">
        <route edges="right0C0 C0bottom2"/>
    </vehicle>
    <vehicle id="veh277" depart="831.00">
        <route edges="left1A1 A1B1 B1B0 B0bottom1"/>
    </vehicle>
    <vehicle id="veh278" depart="834.00">
        <route edges="bottom2C0 C0B0 B0A0 A0A1 A1A2 A2top0"/>
    </vehicle>
    <vehicle id="veh279" depart="837.00">
        <route edges="bottom0A0 A0left0"/>
    </vehicle>
    <vehicle id="veh280" depart="840.00">
        <route edges="top0A2 A2B2 B2C2 C2C1 C1C0 C0bottom2"/>
    </vehicle>
    <vehicle id="veh281" depart="843.00">
        <route edges="top0A2 A2A1 A1left1"/>
    </vehicle>
    <vehicle id="veh282" depart="846.00">
        <route edges="right1C1 C1C2 C2top2"/>
    </vehicle>
    <vehicle id="veh283" depart="849.00">
        <route edges="left0A0 A0B0 B0B1 B1B2 B2top1"/>
    </vehicle>
    <vehicle id="veh284" depart="852.00">
        <route edges="right2C2 C2top2"/>
    </vehicle>
    <vehicle id="veh285" depart="855.00">
        <route edges="left2A2 A2top0"/>
    </vehicle>
    <vehicle id="veh286" depart="858.00">
        <route edges="bottom1B0 B0B1 B1B2 B2C2 C2right2"/>
    </vehicle>
    <vehicle id="veh287" depart="861.00">
        <route edges="right0C0 C0B0 B0bottom1"/>
    </vehicle>
    <vehicle id="veh288" depart="864.00">
        <route edges="right2C2 C2B2 B2A2 A2left2"/>
    </vehicle>
    <vehicle id="veh289" depart="867.00">
        <route edges="top0A2 A2A1 A1A0 A0bottom0"/>
    </vehicle>
    <vehicle id="veh290" depart="870.00">
        <route edges="bottom0A0 A0A1 A1A2 A2left2"/>
    </vehicle>
    <vehicle id="veh291" depart="873.00">
        <route edges="right2C2 C2C1 C1C0 C0right0"/>
    </vehicle>
    <vehicle id="veh292" depart="876.00">
        <route edges="left1A1 A1B1 B1C1 C1C0 C0right0"/>
    </vehicle>
    <vehicle id="veh293" depart="879.00">
        <route edges="left1A1 A1A0 A0left0"/>
    </vehicle>
    <vehicle id="veh294" depart="882.00">
        <route edges="right2C2 C2B2 B2top1"/>
    </vehicle>
    <vehicle id="veh295" depart="885.00">
        <route edges="top1B2 B2B1 B1B0 B0bottom1"/>
    </vehicle>
    <vehicle id="veh296" depart="888.00">
        <route edges="top0A2 A2left2"/>
    </vehicle>
    <vehicle id="veh297" depart="891.00">
        <route edges="left0A0 A0A1 A1A2 A2top0"/>
    </vehicle>
    <vehicle id="veh298" depart="894.00">
        <route edges="top2C2 C2right2"/>
    </vehicle>
    <vehicle id="veh299" depart="897.00">
        <route edges="bottom2C0 C0B0 B0A0 A0A1 A1A2 A2top0"/>
    </vehicle>
    <vehicle id="veh300" depart="900.00">
        <route edges="left1A1 A1A2 A2top0"/>
    </vehicle>
    <vehicle id="veh301" depart="903.00">
        <route edges="left1A1 A1A2 A2top0"/>
    </vehicle>
    <vehicle id="veh302" depart="906.00">
        <route edges="bottom2C0 C0C1 C1C2 C2B2 B2top1"/>
    </vehicle>
    <vehicle id="veh303" depart="909.00">
        <route edges="top0A2 A2B2 B2top1"/>
    </vehicle>
    <vehicle id="veh304" depart="912.00">
        <route edges="bottom2C0 C0C1 C1right1"/>
    </vehicle>
    <vehicle id="veh305" depart="915.00">
        <route edges="top1B2 B2A2 A2left2"/>
    </vehicle>
    <vehicle id="veh306" depart="918.00">
        <route edges="bottom0A0 A0A1 A1A2 A2B2 B2top1"/>
    </vehicle>
    <vehicle id="veh307" depart="921.00">
        <route edges="right0C0 C0B0 B0B1 B1B2 B2top1"/>
    </vehicle>
    <vehicle id="veh308" depart="924.00">
        <route edges="top2C2 C2C1 C1C0 C0bottom2"/>
    </vehicle>
    <vehicle id="veh309" depart="927.00">
        <route edges="top0A2 A2A1 A1A0 A0bottom0"/>
    </vehicle>
    <vehicle id="veh310" depart="930.00">
        <route edges="right0C0 C0C1 C1right1"/>
    </vehicle>
    <vehicle id="veh311" depart="933.00">
        <route edges="bottom0A0 A0B0 B0C0 C0bottom2"/>
    </vehicle>
    <vehicle id="veh312" depart="936.00">
        <route edges="bottom1B0 B0C0 C0right0"/>
    </vehicle>
    <vehicle id="veh313" depart="939.00">
        <route edges="right1C1 C1B1 B1A1 A1left1"/>
    </vehicle>
    <vehicle id="veh314" depart="942.00">
        <route edges="bottom2C0 C0C1 C1right1"/>
    </vehicle>
    <vehicle id="veh315" depart="945.00">
        <route edges="right0C0 C0C1 C1right1"/>
    </vehicle>
    <vehicle id="veh316" depart="948.00">
        <route edges="left1A1 A1A2 A2top0"/>
    </vehicle>
    <vehicle id="veh317" depart="951.00">
        <route edges="top2C2 C2C1 C1C0 C0right0"/>
    </vehicle>
    <vehicle id="veh318" depart="954.00">
        <route edges="left2A2 A2B2 B2top1"/>
    </vehicle>
    <vehicle id="veh319" depart="957.00">
        <route edges="right2C2 C2C1 C1C0 C0right0"/>
    </vehicle>
    <vehicle id="veh320" depart="960.00">
        <route edges="top1B2 B2A2 A2top0"/>
    </vehicle>
    <vehicle id="veh321" depart="963.00">
        <route edges="top0A2 A2B2 B2C2 C2C1 C1C0 C0bottom2"/>
    </vehicle>
    <vehicle id="veh322" depart="966.00">
        <route edges="top1B2 B2B1 B1C1 C1right1"/>
    </vehicle>
    <vehicle id="veh323" depart="969.00">
        <route edges="top1B2 B2C2 C2right2"/>
    </vehicle>
    <vehicle id="veh324" depart="972.00">
        <route edges="top2C2 C2C1 C1C0 C0bottom2"/>
    </vehicle>
    <vehicle id="veh325" depart="975.00">
        <route edges="top0A2 A2A1 A1A0 A0B0 B0bottom1"/>
    </vehicle>
    <vehicle id="veh326" depart="978.00">
        <route edges="left2A2 A2A1 A1A0 A0left0"/>
    </vehicle>
    <vehicle id="veh327" depart="981.00">
        <route edges="right2C2 C2top2"/>
    </vehicle>
    <vehicle id="veh328" depart="984.00">
        <route edges="bottom2C0 C0B0 B0bottom1"/>
    </vehicle>
    <vehicle id="veh329" depart="987.00">
        <route edges="left0A0 A0B0 B0C0 C0C1 C1C2 C2top2"/>
    </vehicle>
    <vehicle id="veh330" depart="990.00">
        <route edges="bottom0A0 A0A1 A1A2 A2left2"/>
    </vehicle>
    <vehicle id="veh331" depart="993.00">
        <route edges="bottom1B0 B0C0 C0bottom2"/>
    </vehicle>
    <vehicle id="veh332" depart="996.00">
        <route edges="top0A2 A2A1 A1left1"/>
    </vehicle>
    <vehicle id="veh333" depart="999.00">
        <route edges="bottom0A0 A0B0 B0bottom1"/>
    </vehicle>
    <vehicle id="veh334" depart="1002.00">
        <route edges="right0C0 C0C1 C1C2 C2right2"/>
    </vehicle>
    <vehicle id="veh335" depart="1005.00">
        <route edges="bottom0A0 A0left0"/>
    </vehicle>
    <vehicle id="veh336" depart="1008.00">
        <route edges="bottom2C0 C0C1 C1B1 B1A1 A1left1"/>
    </vehicle>
    <vehicle id="veh337" depart="1011.00">
        <route edges="bottom2C0 C0right0"/>
    </vehicle>
    <vehicle id="veh338" depart="1014.00">
        <route edges="right1C1 C1B1 B1A1 A1left1"/>
    </vehicle>
    <vehicle id="veh339" depart="1017.00">
        <route edges="bottom2C0 C0C1 C1C2 C2B2 B2A2 A2left2"/>
    </vehicle>
    <vehicle id="veh340" depart="1020.00">
        <route edges="bottom2C0 C0C1 C1right1"/>
    </vehicle>
    <vehicle id="veh341" depart="1023.00">
        <route edges="left0A0 A0B0 B0B1 B1B2 B2top1"/>
    </vehicle>
    <vehicle id="veh342" depart="1026.00">
        <route edges="top0A2 A2A1 A1A0 A0B0 B0bottom1"/>
    </vehicle>
    <vehicle id="veh343" depart="1029.00">
        <route edges="left0A0 A0A1 A1A2 A2B2 B2C2 C2right2"/>
    </vehicle>
    <vehicle id="veh344" depart="1032.00">
        <route edges="top1B2 B2A2 A2top0"/>
    </vehicle>
    <vehicle id="veh345" depart="1035.00">
        <route edges="right0C0 C0C1 C1C2 C2top2"/>
    </vehicle>
    <vehicle id="veh346" depart="1038.00">
        <route edges="left2A2 A2A1 A1left1"/>
    </vehicle>
    <vehicle id="veh347" depart="1041.00">
        <route edges="bottom0A0 A0A1 A1B1 B1C1 C1C2 C2top2"/>
    </vehicle>
    <vehicle id="veh348" depart="1044.00">
        <route edges="right0C0 C0B0 B0B1 B1B2 B2top1"/>
    </vehicle>
    <vehicle id="veh349" depart="1047.00">
        <route edges="left0A0 A0B0 B0C0 C0C1 C1C2 C2top2"/>
    </vehicle>
    <vehicle id="veh350" depart="1050.00">
        <route edges="right1C1 C1B1 B1A1 A1left1"/>
    </vehicle>
    <vehicle id="veh351" depart="1053.00">
        <route edges="bottom0A0 A0B0 B0bottom1"/>
    </vehicle>
    <vehicle id="veh352" depart="1056.00">
        <route edges="left1A1 A1B1 B1C1 C1right1"/>
    </vehicle>
    <vehicle id="veh353" depart="1059.00">
        <route edges="right2C2 C2C1 C1C0 C0bottom2"/>
    </vehicle>
    <vehicle id="veh354" depart="1062.00">
        <route edges="bottom1B0 B0A0 A0left0"/>
    </vehicle>
    <vehicle id="veh355" depart="1065.00">
        <route edges="left0A0 A0A1 A1A2 A2left2"/>
    </vehicle>
    <vehicle id="veh356" depart="1068.00">
        <route edges="right1C1 C1C2 C2top2"/>
    </vehicle>
    <vehicle id="veh357" depart="1071.00">
        <route edges="left0A0 A0B0 B0B1 B1B2 B2top1"/>
    </vehicle>
    <vehicle id="veh358" depart="1074.00">
        <route edges="bottom1B0 B0B1 B1C1 C1right1"/>
    </vehicle>
    <vehicle id="veh359" depart="1077.00">
        <route edges="B2C2 C2C1 C1right1"/>
    </vehicle>
    <vehicle id="veh360" depart="1080.00">
        <route edges="top1B2 B2B1 B1C1 C1right1"/>
    </vehicle>
    <vehicle id="veh361" depart="1083.00">
        <route edges="bottom0A0 A0A1 A1A2 A2left2"/>
    </vehicle>
    <vehicle id="veh362" depart="1086.00">
        <route edges="right2C2 C2C1 C1C0 C0B0 B0A0 A0left0"/>
    </vehicle>
    <vehicle id="veh363" depart="1089.00">
        <route edges="left2A2 A2B2 B2B1 B1B0 B0bottom1"/>
    </vehicle>
    <vehicle id="veh364" depart="1092.00">
        <route edges="top2C2 C2C1 C1C0 C0bottom2"/>
    </vehicle>
    <vehicle id="veh365" depart="1095.00">
        <route edges="top1B2 B2A2 A2left2"/>
    </vehicle>
    <vehicle id="veh366" depart="1098.00">
        <route edges="top0A2 A2A1 A1A0 A0B0 B0bottom1"/>
    </vehicle>
    <vehicle id="veh367" depart="1101.00">
        <route edges="top1B2 B2B1 B1B0 B0A0 A0left0"/>
    </vehicle>
    <vehicle id="veh368" depart="1104.00">
        <route edges="top0A2 A2A1 A1left1"/>
    </vehicle>
    <vehicle id="veh369" depart="1107.00">
        <route edges="right0C0 C0B0 B0B1 B1B2 B2top1"/>
    </vehicle>
    <vehicle id="veh370" depart="1110.00">
        <route edges="bottom1B0 B0B1 B1C1 C1right1"/>
    </vehicle>
    <vehicle id="veh371" depart="1113.00">
        <route edges="left0A0 A0A1 A1A2 A2left2"/>
    </vehicle>
    <vehicle id="veh372" depart="1116.00">
        <route edges="bottom0A0 A0A1 A1A2 A2left2"/>
    </vehicle>
    <vehicle id="veh373" depart="1119.00">
        <route edges="left2A2 A2B2 B2B1 B1B0 B0C0 C0right0"/>
    </vehicle>
    <vehicle id="veh374" depart="1122.00">
        <route edges="left1A1 A1B1 B1C1 C1C0 C0right0"/>
    </vehicle>
    <vehicle id="veh375" depart="1125.00">
        <route edges="bottom1B0 B0B1 B1B2 B2A2 A2top0"/>
    </vehicle>
    <vehicle id="veh376" depart="1128.00">
        <route edges="left2A2 A2B2 B2C2 C2top2"/>
    </vehicle>
    <vehicle id="veh377" depart="1131.00">
        <route edges="top0A2 A2B2 B2C2 C2C1 C1C0 C0bottom2"/>
    </vehicle>
    <vehicle id="veh378" depart="1134.00">
        <route edges="bottom0A0 A0A1 A1A2 A2top0"/>
    </vehicle>
    <vehicle id="veh379" depart="1137.00">
        <route edges="right2C2 C2B2 B2A2 A2A1 A1left1"/>
    </vehicle>
    <vehicle id="veh380" depart="1140.00">
        <route edges="right0C0 C0B0 B0bottom1"/>
    </vehicle>
    <vehicle id="veh381" depart="1143.00">
        <route edges="bottom0A0 A0A1 A1B1 B1C1 C1C2 C2top2"/>
    </vehicle>
    <vehicle id="veh382" depart="1146.00">
        <route edges="top0A2 A2A1 A1left1"/>
    </vehicle>
    <vehicle id="veh383" depart="1149.00">
        <route edges="right1C1 C1B1 B1A1 A1A2 A2left2"/>
    </vehicle>
    <vehicle id="veh384" depart="1152.00">
        <route edges="left1A1 A1B1 B1B2 B2top1"/>
    </vehicle>
    <vehicle id="veh385" depart="1155.00">
        <route edges="left0A0 A0A1 A1A2 A2top0"/>
    </vehicle>
    <vehicle id="veh386" depart="1158.00">
        <route edges="left1A1 A1B1 B1C1 C1C0 C0bottom2"/>
    </vehicle>
    <vehicle id="veh387" depart="1161.00">
        <route edges="left0A0 A0A1 A1left1"/>
    </vehicle>
    <vehicle id="veh388" depart="1164.00">
        <route edges="right2C2 C2B2 B2A2 A2left2"/>
    </vehicle>
    <vehicle id="veh389" depart="1167.00">
        <route edges="top2C2 C2B2 B2top1"/>
    </vehicle>
    <vehicle id="veh390" depart="1170.00">
        <route edges="right2C2 C2B2 B2A2 A2left2"/>
    </vehicle>
    <vehicle id="veh391" depart="1173.00">
        <route edges="top0A2 A2A1 A1A0 A0left0"/>
    </vehicle>
    <vehicle id="veh392" depart="1176.00">
        <route edges="bottom1B0 B0A0 A0left0"/>
    </vehicle>
    <vehicle id="veh393" depart="1179.00">
        <route edges="right2C2 C2C1 C1C0 C0right0"/>
    </vehicle>
    <vehicle id="veh394" depart="1182.00">
        <route edges="bottom2C0 C0B0 B0A0 A0A1 A1A2 A2top0"/>
    </vehicle>
    <vehicle id="veh395" depart="1185.00">
        <route edges="top1B2 B2B1 B1B0 B0C0 C0bottom2"/>
    </vehicle>
    <vehicle id="veh396" depart="1188.00">
        <route edges="bottom1B0 B0B1 B1A1 A1left1"/>
    </vehicle>
    <vehicle id="veh397" depart="1191.00">
        <route edges="bottom1B0 B0A0 A0left0"/>
    </vehicle>
    <vehicle id="veh398" depart="1194.00">
        <route edges="left1A1 A1A0 A0bottom0"/>
    </vehicle>
    <vehicle id="veh399" depart="1197.00">
        <route edges="top2C2 C2C1 C1C0 C0B0 B0bottom1"/>
    </vehicle>
    <vehicle id="veh400" depart="1200.00">
        <route edges="right0C0 C0bottom2"/>
    </vehicle>
    <vehicle id="veh401" depart="1203.00">
        <route edges="top0A2 A2A1 A1B1 B1C1 C1right1"/>
    </vehicle>
    <vehicle id="veh402" depart="1206.00">
        <route edges="left1A1 A1A2 A2left2"/>
    </vehicle>
    <vehicle id="veh403" depart="1209.00">
        <route edges="left1A1 A1A0 A0bottom0"/>
    </vehicle>
    <vehicle id="veh404" depart="1212.00">
        <route edges="left1A1 A1B1 B1C1 C1C0 C0right0"/>
    </vehicle>
    <vehicle id="veh405" depart="1215.00">
        <route edges="top2C2 C2C1 C1right1"/>
    </vehicle>
    <vehicle id="veh406" depart="1218.00">
        <route edges="right1C1 C1C0 C0bottom2"/>
    </vehicle>
    <vehicle id="veh407" depart="1221.00">
        <route edges="bottom0A0 A0A1 A1A2 A2left2"/>
    </vehicle>
    <vehicle id="veh408" depart="1224.00">
        <route edges="left1A1 A1B1 B1C1 C1C0 C0bottom2"/>
    </vehicle>
    <vehicle id="veh409" depart="1227.00">
        <route edges="bottom1B0 B0B1 B1B2 B2A2 A2top0"/>
    </vehicle>
    <vehicle id="veh410" depart="1230.00">
        <route edges="right0C0 C0C1 C1right1"/>
    </vehicle>
    <vehicle id="veh411" depart="1233.00">
        <route edges="top0A2 A2B2 B2C2 C2C1 C1C0 C0bottom2"/>
    </vehicle>
    <vehicle id="veh412" depart="1236.00">
        <route edges="bottom1B0 B0B1 B1C1 C1right1"/>
    </vehicle>
    <vehicle id="veh413" depart="1239.00">
        <route edges="left1A1 A1A2 A2B2 B2C2"/>
    </vehicle>
    <vehicle id="veh414" depart="1242.00">
        <route edges="bottom1B0 B0C0 C0right0"/>
    </vehicle>
    <vehicle id="veh415" depart="1245.00">
        <route edges="top2C2 C2B2 B2top1"/>
    </vehicle>
    <vehicle id="veh416" depart="1248.00">
        <route edges="bottom2C0 C0C1 C1C2 C2top2"/>
    </vehicle>
    <vehicle id="veh417" depart="1251.00">
        <route edges="right1C1 C1B1 B1A1 A1left1"/>
    </vehicle>
    <vehicle id="veh418" depart="1254.00">
        <route edges="bottom0A0 A0A1 A1left1"/>
    </vehicle>
    <vehicle id="veh419" depart="1257.00">
        <route edges="left0A0 A0B0 B0C0 C0C1 C1C2 C2top2"/>
    </vehicle>
    <vehicle id="veh420" depart="1260.00">
        <route edges="left1A1 A1B1 B1B0 B0bottom1"/>
    </vehicle>
    <vehicle id="veh421" depart="1263.00">
        <route edges="bottom1B0 B0B1 B1B2 B2C2 C2top2"/>
    </vehicle>
    <vehicle id="veh422" depart="1266.00">
        <route edges="bottom1B0 B0B1 B1B2 B2C2 C2right2"/>
    </vehicle>
    <vehicle id="veh423" depart="1269.00">
        <route edges="right0C0 C0B0 B0B1 B1B2 B2top1"/>
    </vehicle>
    <vehicle id="veh424" depart="1272.00">
        <route edges="right0C0 C0B0 B0B1 B1B2 B2A2 A2left2"/>
    </vehicle>
    <vehicle id="veh425" depart="1275.00">
        <route edges="top1B2 B2C2 C2top2"/>
    </vehicle>
    <vehicle id="veh426" depart="1278.00">
        <route edges="top0A2 A2B2 B2C2 C2C1 C1C0 C0bottom2"/>
    </vehicle>
    <vehicle id="veh427" depart="1281.00">
        <route edges="bottom1B0 B0B1 B1C1 C1right1"/>
    </vehicle>
    <vehicle id="veh428" depart="1284.00">
        <route edges="left0A0 A0A1 A1A2 A2B2 B2C2 C2right2"/>
    </vehicle>
    <vehicle id="veh429" depart="1287.00">
        <route edges="bottom2C0 C0C1 C1C2 C2B2 B2top1"/>
    </vehicle>
    <vehicle id="veh430" depart="1290.00">
        <route edges="top0A2 A2A1 A1left1"/>
    </vehicle>
    <vehicle id="veh431" depart="1293.00">
        <route edges="right0C0 C0B0 B0A0 A0bottom0"/>
    </vehicle>
    <vehicle id="veh432" depart="1296.00">
        <route edges="bottom0A0 A0A1 A1left1"/>
    </vehicle>
    <vehicle id="veh433" depart="1299.00">
        <route edges="right1C1 C1B1 B1A1 A1A2 A2left2"/>
    </vehicle>
    <vehicle id="veh434" depart="1302.00">
        <route edges="right2C2 C2C1 C1C0 C0right0"/>
    </vehicle>
    <vehicle id="veh435" depart="1305.00">
        <route edges="left1A1 A1B1 B1C1 C1C0 C0bottom2"/>
    </vehicle>
    <vehicle id="veh436" depart="1308.00">
        <route edges="top0A2 A2A1 A1A0 A0bottom0"/>
    </vehicle>
    <vehicle id="veh437" depart="1311.00">
        <route edges="bottom2C0 C0B0 B0bottom1"/>
    </vehicle>
    <vehicle id="veh438" depart="1314.00">
        <route edges="bottom1B0 B0B1 B1B2 B2A2 A2top0"/>
    </vehicle>
    <vehicle id="veh439" depart="1317.00">
        <route edges="right0C0 C0B0 B0A0 A0A1 A1left1"/>
    </vehicle>
    <vehicle id="veh440" depart="1320.00">
        <route edges="right0C0 C0B0 B0B1 B1B2 B2A2 A2left2"/>
    </vehicle>
    <vehicle id="veh441" depart="1323.00">
        <route edges="right0C0 C0B0 B0B1 B1B2 B2A2 A2left2"/>
    </vehicle>
    <vehicle id="veh442" depart="1326.00">
        <route edges="right1C1 C1B1 B1A1 A1A0 A0bottom0"/>
    </vehicle>
    <vehicle id="veh443" depart="1329.00">
        <route edges="right2C2 C2C1 C1C0 C0B0 B0A0 A0left0"/>
    </vehicle>
    <vehicle id="veh444" depart="1332.00">
        <route edges="top2C2 C2C1 C1C0 C0bottom2"/>
    </vehicle>
    <vehicle id="veh445" depart="1335.00">
        <route edges="left2A2 A2top0"/>
    </vehicle>
    <vehicle id="veh446" depart="1338.00">
        <route edges="right1C1 C1C0 C0right0"/>
    </vehicle>
    <vehicle id="veh447" depart="1341.00">
        <route edges="top0A2 A2A1 A1B1 B1C1 C1right1"/>
    </vehicle>
    <vehicle id="veh448" depart="1344.00">
        <route edges="left2A2 A2B2 B2C2 C2top2"/>
    </vehicle>
    <vehicle id="veh449" depart="1347.00">
        <route edges="top1B2 B2C2 C2right2"/>
    </vehicle>
    <vehicle id="veh450" depart="1350.00">
        <route edges="left1A1 A1B1 B1B0 B0bottom1"/>
    </vehicle>
    <vehicle id="veh451" depart="1353.00">
        <route edges="right0C0 C0C1 C1C2 C2right2"/>
    </vehicle>
    <vehicle id="veh452" depart="1356.00">
        <route edges="right0C0 C0B0 B0B1 B1B2 B2top1"/>
    </vehicle>
    <vehicle id="veh453" depart="1359.00">
        <route edges="left2A2 A2B2 B2C2 C2right2"/>
    </vehicle>
    <vehicle id="veh454" depart="1362.00">
        <route edges="left0A0 A0bottom0"/>
    </vehicle>
    <vehicle id="veh455" depart="1365.00">
        <route edges="right2C2 C2C1 C1C0 C0bottom2"/>
    </vehicle>
    <vehicle id="veh456" depart="1368.00">
        <route edges="top0A2 A2left2"/>
    </vehicle>
    <vehicle id="veh457" depart="1371.00">
        <route edges="right1C1 C1B1 B1A1 A1A0 A0bottom0"/>
    </vehicle>
    <vehicle id="veh458" depart="1374.00">
        <route edges="right0C0 C0B0 B0A0 A0A1 A1A2 A2top0"/>
    </vehicle>
    <vehicle id="veh459" depart="1377.00">
        <route edges="bottom0A0 A0B0 B0C0 C0right0"/>
    </vehicle>
    <vehicle id="veh460" depart="1380.00">
        <route edges="right0C0 C0B0 B0A0 A0A1 A1left1"/>
    </vehicle>
    <vehicle id="veh461" depart="1383.00">
        <route edges="left0A0 A0A1 A1A2 A2top0"/>
    </vehicle>
    <vehicle id="veh462" depart="1386.00">
        <route edges="bottom2C0 C0B0 B0A0 A0bottom0"/>
    </vehicle>
    <vehicle id="veh463" depart="1389.00">
        <route edges="top1B2 B2C2 C2top2"/>
    </vehicle>
    <vehicle id="veh464" depart="1392.00">
        <route edges="right1C1 C1C2 C2right2"/>
    </vehicle>
    <vehicle id="veh465" depart="1395.00">
        <route edges="left2A2 A2B2 B2C2 C2C1 C1right1"/>
    </vehicle>
    <vehicle id="veh466" depart="1398.00">
        <route edges="bottom2C0 C0right0"/>
    </vehicle>
    <vehicle id="veh467" depart="1401.00">
        <route edges="right0C0 C0C1 C1C2 C2right2"/>
    </vehicle>
    <vehicle id="veh468" depart="1404.00">
        <route edges="bottom1B0 B0B1 B1C1 C1right1"/>
    </vehicle>
    <vehicle id="veh469" depart="1407.00">
        <route edges="bottom1B0 B0B1 B1B2 B2top1"/>
    </vehicle>
    <vehicle id="veh470" depart="1410.00">
        <route edges="top2C2 C2C1 C1B1 B1A1 A1A0 A0bottom0"/>
    </vehicle>
    <vehicle id="veh471" depart="1413.00">
        <route edges="bottom2C0 C0C1 C1C2 C2B2 B2A2 A2left2"/>
    </vehicle>
    <vehicle id="veh472" depart="1416.00">
        <route edges="left0A0 A0bottom0"/>
    </vehicle>
    <vehicle id="veh473" depart="1419.00">
        <route edges="top1B2 B2B1 B1C1 C1right1"/>
    </vehicle>
    <vehicle id="veh474" depart="1422.00">
        <route edges="left1A1 A1A2 A2top0"/>
    </vehicle>
    <vehicle id="veh475" depart="1425.00">
        <route edges="right1C1 C1B1 B1A1 A1A0 A0bottom0"/>
    </vehicle>
    <vehicle id="veh476" depart="1428.00">
        <route edges="bottom0A0 A0A1 A1A2 A2B2 B2C2 C2right2"/>
    </vehicle>
    <vehicle id="veh477" depart="1431.00">
        <route edges="left0A0 A0B0 B0bottom1"/>
    </vehicle>
    <vehicle id="veh478" depart="1434.00">
        <route edges="left2A2 A2A1 A1left1"/>
    </vehicle>
    <vehicle id="veh479" depart="1437.00">
        <route edges="left0A0 A0B0 B0C0 C0C1 C1C2 C2top2"/>
    </vehicle>
    <vehicle id="veh480" depart="1440.00">
        <route edges="top1B2 B2B1 B1A1 A1left1"/>
    </vehicle>
    <vehicle id="veh481" depart="1443.00">
        <route edges="top1B2 B2A2 A2top0"/>
    </vehicle>
    <vehicle id="veh482" depart="1446.00">
        <route edges="left2A2 A2A1 A1left1"/>
    </vehicle>
    <vehicle id="veh483" depart="1449.00">
        <route edges="top1B2 B2C2 C2top2"/>
    </vehicle>
    <vehicle id="veh484" depart="1452.00">
        <route edges="bottom2C0 C0C1 C1C2 C2right2"/>
    </vehicle>
    <vehicle id="veh485" depart="1455.00">
        <route edges="bottom0A0 A0left0"/>
    </vehicle>
    <vehicle id="veh486" depart="1458.00">
        <route edges="right2C2 C2B2 B2A2 A2left2"/>
    </vehicle>
    <vehicle id="veh487" depart="1461.00">
        <route edges="top1B2 B2C2 C2right2"/>
    </vehicle>
    <vehicle id="veh488" depart="1464.00">
        <route edges="right2C2 C2C1 C1C0 C0B0 B0A0 A0left0"/>
    </vehicle>
    <vehicle id="veh489" depart="1467.00">
        <route edges="right2C2 C2top2"/>
    </vehicle>
    <vehicle id="veh490" depart="1470.00">
        <route edges="left2A2 A2A1 A1A0 A0bottom0"/>
    </vehicle>
    <vehicle id="veh491" depart="1473.00">
        <route edges="bottom2C0 C0C1 C1C2 C2B2 B2A2 A2left2"/>
    </vehicle>
    <vehicle id="veh492" depart="1476.00">
        <route edges="right2C2 C2B2 B2A2 A2A1 A1left1"/>
    </vehicle>
    <vehicle id="veh493" depart="1479.00">
        <route edges="bottom2C0 C0C1 C1B1 B1A1 A1left1"/>
    </vehicle>
    <vehicle id="veh494" depart="1482.00">
        <route edges="left1A1 A1B1 B1C1 C1C0 C0bottom2"/>
    </vehicle>
    <vehicle id="veh495" depart="1485.00">
        <route edges="top1B2 B2B1 B1B0 B0C0 C0bottom2"/>
    </vehicle>
    <vehicle id="veh496" depart="1488.00">
        <route edges="bottom2C0 C0C1 C1C2 C2B2 B2A2 A2left2"/>
    </vehicle>
    <vehicle id="veh497" depart="1491.00">
        <route edges="top2C2 C2C1 C1C0 C0right0"/>
    </vehicle>
    <vehicle id="veh498" depart="1494.00">
        <route edges="left0A0 A0B0 B0C0 C0bottom2"/>
    </vehicle>
    <vehicle id="veh499" depart="1497.00">
        <route edges="bottom1B0 B0B1 B1B2 B2C2 C2top2"/>
    </vehicle>
    <vehicle id="veh500" depart="1500.00">
        <route edges="left2A2 A2B2 B2top1"/>
    </vehicle>
    <vehicle id="veh501" depart="1503.00">
        <route edges="right0C0 C0B0 B0A0 A0bottom0"/>
    </vehicle>
    <vehicle id="veh502" depart="1506.00">
        <route edges="right1C1 C1B1 B1A1 A1A2 A2left2"/>
    </vehicle>
    <vehicle id="veh503" depart="1509.00">
        <route edges="bottom2C0 C0C1 C1right1"/>
    </vehicle>
    <vehicle id="veh504" depart="1512.00">
        <route edges="bottom1B0 B0B1 B1B2 B2A2 A2left2"/>
    </vehicle>
    <vehicle id="veh505" depart="1515.00">
        <route edges="top0A2 A2A1 A1left1"/>
    </vehicle>
    <vehicle id="veh506" depart="1518.00">
        <route edges="left0A0 A0B0 B0B1 B1B2 B2top1"/>
    </vehicle>
    <vehicle id="veh507" depart="1521.00">
        <route edges="bottom2C0 C0C1 C1C2 C2right2"/>
    </vehicle>
    <vehicle id="veh508" depart="1524.00">
        <route edges="top2C2 C2C1 C1B1 B1A1 A1A0 A0bottom0"/>
    </vehicle>
    <vehicle id="veh509" depart="1527.00">
        <route edges="left2A2 A2B2 B2C2 C2C1 C1right1"/>
    </vehicle>
    <vehicle id="veh510" depart="1530.00">
        <route edges="left1A1 A1B1 B1C1 C1C2 C2top2"/>
    </vehicle>
    <vehicle id="veh511" depart="1533.00">
        <route edges="left2A2 A2A1 A1left1"/>
    </vehicle>
    <vehicle id="veh512" depart="1536.00">
        <route edges="right0C0 C0bottom2"/>
    </vehicle>
    <vehicle id="veh513" depart="1539.00">
        <route edges="left1A1 A1B1 B1C1 C1C0 C0bottom2"/>
    </vehicle>
    <vehicle id="veh514" depart="1542.00">
        <route edges="top0A2 A2B2 B2top1"/>
    </vehicle>
    <vehicle id="veh515" depart="1545.00">
        <route edges="right0C0 C0C1 C1C2 C2right2"/>
    </vehicle>
    <vehicle id="veh516" depart="1548.00">
        <route edges="right2C2 C2B2 B2top1"/>
    </vehicle>
    <vehicle id="veh517" depart="1551.00">
        <route edges="top2C2 C2C1 C1B1 B1A1 A1left1"/>
    </vehicle>
    <vehicle id="veh518" depart="1554.00">
        <route edges="top0A2 A2A1 A1A0 A0left0"/>
    </vehicle>
    <vehicle id="veh519" depart="1557.00">
        <route edges="right1C1 C1B1 B1A1 A1left1"/>
    </vehicle>
    <vehicle id="veh520" depart="1560.00">
        <route edges="left2A2 A2B2 B2C2 C2C1 C1right1"/>
    </vehicle>
    <vehicle id="veh521" depart="1563.00">
        <route edges="top0A2 A2A1 A1B1 B1C1 C1right1"/>
    </vehicle>
    <vehicle id="veh522" depart="1566.00">
        <route edges="bottom2C0 C0B0 B0bottom1"/>
    </vehicle>
    <vehicle id="veh523" depart="1569.00">
        <route edges="bottom2C0 C0C1 C1C2 C2B2 B2top1"/>
    </vehicle>
    <vehicle id="veh524" depart="1572.00">
        <route edges="left2A2 A2A1 A1A0 A0bottom0"/>
    </vehicle>
    <vehicle id="veh525" depart="1575.00">
        <route edges="right1C1 C1C0 C0right0"/>
    </vehicle>
    <vehicle id="veh526" depart="1578.00">
        <route edges="right0C0 C0C1 C1C2 C2right2"/>
    </vehicle>
    <vehicle id="veh527" depart="1581.00">
        <route edges="bottom2C0 C0B0 B0A0 A0left0"/>
    </vehicle>
    <vehicle id="veh528" depart="1584.00">
        <route edges="bottom0A0 A0B0 B0bottom1"/>
    </vehicle>
    <vehicle id="veh529" depart="1587.00">
        <route edges="left2A2 A2B2 B2B1 B1B0 B0bottom1"/>
    </vehicle>
    <vehicle id="veh530" depart="1590.00">
        <route edges="left0A0 A0B0 B0C0 C0C1 C1right1"/>
    </vehicle>
    <vehicle id="veh531" depart="1593.00">
        <route edges="bottom0A0 A0A1 A1A2 A2B2 B2C2 C2right2"/>
    </vehicle>
    <vehicle id="veh532" depart="1596.00">
        <route edges="right0C0 C0B0 B0B1 B1B2 B2top1"/>
    </vehicle>
    <vehicle id="veh533" depart="1599.00">
        <route edges="top0A2 A2A1 A1left1"/>
    </vehicle>
    <vehicle id="veh534" depart="1602.00">
        <route edges="bottom1B0 B0B1 B1B2 B2A2 A2left2"/>
    </vehicle>
    <vehicle id="veh535" depart="1605.00">
        <route edges="bottom0A0 A0A1 A1A2 A2left2"/>
    </vehicle>
    <vehicle id="veh536" depart="1608.00">
        <route edges="right1C1 C1B1 B1B2 B2top1"/>
    </vehicle>
    <vehicle id="veh537" depart="1611.00">
        <route edges="left0A0 A0B0 B0C0 C0bottom2"/>
    </vehicle>
    <vehicle id="veh538" depart="1614.00">
        <route edges="bottom1B0 B0B1 B1C1 C1right1"/>
    </vehicle>
    <vehicle id="veh539" depart="1617.00">
        <route edges="bottom2C0 C0C1 C1C2 C2B2 B2A2 A2left2"/>
    </vehicle>
    <vehicle id="veh540" depart="1620.00">
        <route edges="bottom1B0 B0C0 C0right0"/>
    </vehicle>
    <vehicle id="veh541" depart="1623.00">
        <route edges="top0A2 A2A1 A1B1 B1C1 C1right1"/>
    </vehicle>
    <vehicle id="veh542" depart="1626.00">
        <route edges="bottom0A0 A0A1 A1A2 A2top0"/>
    </vehicle>
    <vehicle id="veh543" depart="1629.00">
        <route edges="top2C2 C2C1 C1B1 B1A1 A1A0 A0bottom0"/>
    </vehicle>
    <vehicle id="veh544" depart="1632.00">
        <route edges="left2A2 A2B2 B2C2 C2C1 C1right1"/>
    </vehicle>
    <vehicle id="veh545" depart="1635.00">
        <route edges="top2C2 C2C1 C1C0 C0B0 B0A0 A0left0"/>
    </vehicle>
    <vehicle id="veh546" depart="1638.00">
        <route edges="left2A2 A2B2 B2B1 B1B0 B0C0 C0right0"/>
    </vehicle>
    <vehicle id="veh547" depart="1641.00">
        <route edges="bottom0A0 A0A1 A1left1"/>
    </vehicle>
    <vehicle id="veh548" depart="1644.00">
        <route edges="top1B2 B2B1 B1B0 B0A0 A0left0"/>
    </vehicle>
    <vehicle id="veh549" depart="1647.00">
        <route edges="left1A1 A1A2 A2left2"/>
    </vehicle>
    <vehicle id="veh550" depart="1650.00">
        <route edges="left2A2 A2A1 A1A0 A0bottom0"/>
    </vehicle>
    <vehicle id="veh551" depart="1653.00">
        <route edges="bottom0A0 A0A1 A1B1 B1C1 C1C2 C2top2"/>
    </vehicle>
    <vehicle id="veh552" depart="1656.00">
        <route edges="top0A2 A2A1 A1A0 A0B0 B0C0 C0right0"/>
    </vehicle>
    <vehicle id="veh553" depart="1659.00">
        <route edges="bottom2C0 C0C1 C1C2 C2B2 B2A2 A2left2"/>
    </vehicle>
    <vehicle id="veh554" depart="1662.00">
        <route edges="right0C0 C0B0 B0A0 A0A1 A1left1"/>
    </vehicle>
    <vehicle id="veh555" depart="1665.00">
        <route edges="left2A2 A2B2 B2C2 C2top2"/>
    </vehicle>
    <vehicle id="veh556" depart="1668.00">
        <route edges="left1A1 A1A2 A2top0"/>
    </vehicle>
    <vehicle id="veh557" depart="1671.00">
        <route edges="top2C2 C2C1 C1C0 C0bottom2"/>
    </vehicle>
    <vehicle id="veh558" depart="1674.00">
        <route edges="bottom0A0 A0A1 A1A2 A2top0"/>
    </vehicle>
    <vehicle id="veh559" depart="1677.00">
        <route edges="right1C1 C1B1 B1A1 A1A0 A0bottom0"/>
    </vehicle>
    <vehicle id="veh560" depart="1680.00">
        <route edges="left1A1 A1B1 B1C1 C1C0 C0right0"/>
    </vehicle>
    <vehicle id="veh561" depart="1683.00">
        <route edges="top1B2 B2B1 B1B0 B0C0 C0bottom2"/>
    </vehicle>
    <vehicle id="veh562" depart="1686.00">
        <route edges="top1B2 B2B1 B1B0 B0bottom1"/>
    </vehicle>
    <vehicle id="veh563" depart="1689.00">
        <route edges="left1A1 A1B1 B1C1 C1C2 C2right2"/>
    </vehicle>
    <vehicle id="veh564" depart="1692.00">
        <route edges="left1A1 A1B1 B1C1 C1right1"/>
    </vehicle>
    <vehicle id="veh565" depart="1695.00">
        <route edges="bottom2C0 C0B0 B0A0 A0A1 A1A2 A2top0"/>
    </vehicle>
    <vehicle id="veh566" depart="1698.00">
        <route edges="bottom2C0 C0C1 C1C2 C2B2 B2top1"/>
    </vehicle>
    <vehicle id="veh567" depart="1701.00">
        <route edges="bottom1B0 B0B1 B1A1 A1left1"/>
    </vehicle>
    <vehicle id="veh568" depart="1704.00">
        <route edges="bottom2C0 C0B0 B0bottom1"/>
    </vehicle>
    <vehicle id="veh569" depart="1707.00">
        <route edges="left0A0 A0B0 B0bottom1"/>
    </vehicle>
    <vehicle id="veh570" depart="1710.00">
        <route edges="top2C2 C2C1 C1C0 C0right0"/>
    </vehicle>
    <vehicle id="veh571" depart="1713.00">
        <route edges="top1B2 B2B1 B1A1 A1left1"/>
    </vehicle>
    <vehicle id="veh572" depart="1716.00">
        <route edges="left1A1 A1A0 A0bottom0"/>
    </vehicle>
    <vehicle id="veh573" depart="1719.00">
        <route edges="right2C2 C2B2 B2A2 A2top0"/>
    </vehicle>
    <vehicle id="veh574" depart="1722.00">
        <route edges="left0A0 A0bottom0"/>
    </vehicle>
    <vehicle id="veh575" depart="1725.00">
        <route edges="bottom2C0 C0C1 C1C2 C2B2 B2A2 A2left2"/>
    </vehicle>
    <vehicle id="veh576" depart="1728.00">
        <route edges="left1A1 A1B1 B1C1 C1C2 C2top2"/>
    </vehicle>
    <vehicle id="veh577" depart="1731.00">
        <route edges="right2C2 C2B2 B2A2 A2left2"/>
    </vehicle>
    <vehicle id="veh578" depart="1734.00">
        <route edges="left1A1 A1A0 A0left0"/>
    </vehicle>
    <vehicle id="veh579" depart="1737.00">
        <route edges="top2C2 C2B2 B2A2 A2top0"/>
    </vehicle>
    <vehicle id="veh580" depart="1740.00">
        <route edges="top0A2 A2A1 A1A0 A0B0 B0C0 C0right0"/>
    </vehicle>
    <vehicle id="veh581" depart="1743.00">
        <route edges="top1B2 B2B1 B1B0 B0A0 A0bottom0"/>
    </vehicle>
    <vehicle id="veh582" depart="1746.00">
        <route edges="left0A0 A0A1 A1A2 A2top0"/>
    </vehicle>
    <vehicle id="veh583" depart="1749.00">
        <route edges="bottom0A0 A0A1 A1A2 A2B2 B2C2 C2right2"/>
    </vehicle>
    <vehicle id="veh584" depart="1752.00">
        <route edges="left0A0 A0B0 B0C0 C0C1 C1right1"/>
    </vehicle>
    <vehicle id="veh585" depart="1755.00">
        <route edges="right0C0 C0B0 B0A0 A0bottom0"/>
    </vehicle>
    <vehicle id="veh586" depart="1758.00">
        <route edges="bottom0A0 A0left0"/>
    </vehicle>
    <vehicle id="veh587" depart="1761.00">
        <route edges="right1C1 C1B1 B1A1 A1A0 A0bottom0"/>
    </vehicle>
    <vehicle id="veh588" depart="1764.00">
        <route edges="left0A0 A0B0 B0bottom1"/>
    </vehicle>
    <vehicle id="veh589" depart="1767.00">
        <route edges="right0C0 C0B0 B0A0 A0left0"/>
    </vehicle>
    <vehicle id="veh590" depart="1770.00">
        <route edges="right2C2 C2B2 B2A2 A2left2"/>
    </vehicle>
    <vehicle id="veh591" depart="1773.00">
        <route edges="right2C2 C2C1 C1C0 C0bottom2"/>
    </vehicle>
    <vehicle id="veh592" depart="1776.00">
        <route edges="bottom1B0 B0B1 B1A1 A1left1"/>
    </vehicle>
    <vehicle id="veh593" depart="1779.00">
        <route edges="left0A0 A0B0 B0C0 C0right0"/>
    </vehicle>
    <vehicle id="veh594" depart="1782.00">
        <route edges="left1A1 A1A2 A2top0"/>
    </vehicle>
    <vehicle id="veh595" depart="1785.00">
        <route edges="top1B2 B2B1 B1A1 A1left1"/>
    </vehicle>
    <vehicle id="veh596" depart="1788.00">
        <route edges="left0A0 A0A1 A1A2 A2top0"/>
    </vehicle>
    <vehicle id="veh597" depart="1791.00">
        <route edges="bottom2C0 C0B0 B0A0 A0bottom0"/>
    </vehicle>
    <vehicle id="veh598" depart="1794.00">
        <route edges="bottom0A0 A0B0 B0C0 C0bottom2"/>
    </vehicle>
    <vehicle id="veh599" depart="1797.00">
        <route edges="right0C0 C0C1 C1right1"/>
    </vehicle>
    <vehicle id="veh600" depart="1800.00">
        <route edges="top2C2 C2B2 B2A2 A2left2"/>
    </vehicle>
    <vehicle id="veh601" depart="1803.00">
        <route edges="right2C2 C2top2"/>
    </vehicle>
    <vehicle id="veh602" depart="1806.00">
        <route edges="bottom2C0 C0right0"/>
    </vehicle>
    <vehicle id="veh603" depart="1809.00">
        <route edges="right1C1 C1C2 C2top2"/>
    </vehicle>
    <vehicle id="veh604" depart="1812.00">
        <route edges="top1B2 B2B1 B1A1 A1left1"/>
    </vehicle>
    <vehicle id="veh605" depart="1815.00">
        <route edges="right1C1 C1B1 B1A1 A1A0 A0left0"/>
    </vehicle>
    <vehicle id="veh606" depart="1818.00">
        <route edges="left2A2 A2top0"/>
    </vehicle>
    <vehicle id="veh607" depart="1821.00">
        <route edges="bottom0A0 A0A1 A1A2 A2top0"/>
    </vehicle>
    <vehicle id="veh608" depart="1824.00">
        <route edges="left0A0 A0B0 B0bottom1"/>
    </vehicle>
    <vehicle id="veh609" depart="1827.00">
        <route edges="left1A1 A1B1 B1B0 B0bottom1"/>
    </vehicle>
    <vehicle id="veh610" depart="1830.00">
        <route edges="bottom1B0 B0C0 C0bottom2"/>
    </vehicle>
    <vehicle id="veh611" depart="1833.00">
        <route edges="bottom2C0 C0B0 B0A0 A0left0"/>
    </vehicle>
    <vehicle id="veh612" depart="1836.00">
        <route edges="left1A1 A1B1 B1B0 B0bottom1"/>
    </vehicle>
    <vehicle id="veh613" depart="1839.00">
        <route edges="bottom1B0 B0B1 B1B2 B2top1"/>
    </vehicle>
    <vehicle id="veh614" depart="1842.00">
        <route edges="right2C2 C2B2 B2top1"/>
    </vehicle>
    <vehicle id="veh615" depart="1845.00">
        <route edges="right2C2 C2B2 B2A2 A2A1 A1A0 A0bottom0"/>
    </vehicle>
    <vehicle id="veh616" depart="1848.00">
        <route edges="left1A1 A1A2 A2top0"/>
    </vehicle>
    <vehicle id="veh617" depart="1851.00">
        <route edges="bottom0A0 A0A1 A1A2 A2top0"/>
    </vehicle>
    <vehicle id="veh618" depart="1854.00">
        <route edges="bottom0A0 A0B0 B0bottom1"/>
    </vehicle>
    <vehicle id="veh619" depart="1857.00">
        <route edges="right1C1 C1B1 B1B0 B0bottom1"/>
    </vehicle>
    <vehicle id="veh620" depart="1860.00">
        <route edges="left0A0 A0A1 A1A2 A2left2"/>
    </vehicle>
    <vehicle id="veh621" depart="1863.00">
        <route edges="bottom0A0 A0A1 A1A2 A2top0"/>
    </vehicle>
    <vehicle id="veh622" depart="1866.00">
        <route edges="left0A0 A0B0 B0C0 C0right0"/>
    </vehicle>
    <vehicle id="veh623" depart="1869.00">
        <route edges="bottom2C0 C0B0 B0bottom1"/>
    </vehicle>
    <vehicle id="veh624" depart="1872.00">
        <route edges="right1C1 C1C2 C2top2"/>
    </vehicle>
    <vehicle id="veh625" depart="1875.00">
        <route edges="left1A1 A1B1 B1B2 B2top1"/>
    </vehicle>
    <vehicle id="veh626" depart="1878.00">
        <route edges="top2C2 C2C1 C1right1"/>
    </vehicle>
    <vehicle id="veh627" depart="1881.00">
        <route edges="right1C1 C1C0 C0bottom2"/>
    </vehicle>
    <vehicle id="veh628" depart="1884.00">
        <route edges="left1A1 A1A2 A2top0"/>
    </vehicle>
    <vehicle id="veh629" depart="1887.00">
        <route edges="left0A0 A0B0 B0C0 C0C1 C1right1"/>
    </vehicle>
    <vehicle id="veh630" depart="1890.00">
        <route edges="top1B2 B2A2 A2top0"/>
    </vehicle>
    <vehicle id="veh631" depart="1893.00">
        <route edges="top1B2 B2B1 B1B0 B0A0 A0bottom0"/>
    </vehicle>
    <vehicle id="veh632" depart="1896.00">
        <route edges="bottom1B0 B0B1 B1B2 B2top1"/>
    </vehicle>
    <vehicle id="veh633" depart="1899.00">
        <route edges="left0A0 A0A1 A1A2 A2top0"/>
    </vehicle>
    <vehicle id="veh634" depart="1902.00">
        <route edges="top2C2 C2C1 C1C0 C0B0 B0A0 A0left0"/>
    </vehicle>
    <vehicle id="veh635" depart="1905.00">
        <route edges="bottom2C0 C0C1 C1B1 B1A1 A1left1"/>
    </vehicle>
    <vehicle id="veh636" depart="1908.00">
        <route edges="right2C2 C2B2 B2A2 A2A1 A1left1"/>
    </vehicle>
    <vehicle id="veh637" depart="1911.00">
        <route edges="B1B0 B0A0 A0A1 A1B1 B1B2 B2top1"/>
    </vehicle>
    <vehicle id="veh638" depart="1914.00">
        <route edges="left2A2 A2B2 B2C2 C2C1 C1C0 C0bottom2"/>
    </vehicle>
    <vehicle id="veh639" depart="1917.00">
        <route edges="right0C0 C0bottom2"/>
    </vehicle>
    <vehicle id="veh640" depart="1920.00">
        <route edges="right0C0 C0C1 C1right1"/>
    </vehicle>
    <vehicle id="veh641" depart="1923.00">
        <route edges="top2C2 C2B2 B2A2 A2top0"/>
    </vehicle>
    <vehicle id="veh642" depart="1926.00">
        <route edges="left1A1 A1B1 B1C1 C1C2 C2right2"/>
    </vehicle>
    <vehicle id="veh643" depart="1929.00">
        <route edges="left0A0 A0B0 B0C0 C0right0"/>
    </vehicle>
    <vehicle id="veh644" depart="1932.00">
        <route edges="right2C2 C2C1 C1C0 C0right0"/>
    </vehicle>
    <vehicle id="veh645" depart="1935.00">
        <route edges="top2C2 C2C1 C1right1"/>
    </vehicle>
    <vehicle id="veh646" depart="1938.00">
        <route edges="bottom1B0 B0C0 C0bottom2"/>
    </vehicle>
    <vehicle id="veh647" depart="1941.00">
        <route edges="left2A2 A2B2 B2top1"/>
    </vehicle>
    <vehicle id="veh648" depart="1944.00">
        <route edges="left1A1 A1A2 A2left2"/>
    </vehicle>
    <vehicle id="veh649" depart="1947.00">
        <route edges="right2C2 C2B2 B2top1"/>
    </vehicle>
    <vehicle id="veh650" depart="1950.00">
        <route edges="bottom2C0 C0C1 C1B1 B1A1 A1left1"/>
    </vehicle>
    <vehicle id="veh651" depart="1953.00">
        <route edges="left0A0 A0A1 A1left1"/>
    </vehicle>
    <vehicle id="veh652" depart="1956.00">
        <route edges="right0C0 C0B0 B0A0 A0left0"/>
    </vehicle>
    <vehicle id="veh653" depart="1959.00">
        <route edges="bottom1B0 B0C0 C0right0"/>
    </vehicle>
    <vehicle id="veh654" depart="1962.00">
        <route edges="top0A2 A2A1 A1A0 A0B0 B0bottom1"/>
    </vehicle>
    <vehicle id="veh655" depart="1965.00">
        <route edges="bottom1B0 B0B1 B1B2 B2C2 C2right2"/>
    </vehicle>
    <vehicle id="veh656" depart="1968.00">
        <route edges="top1B2 B2B1 B1B0 B0A0 A0bottom0"/>
    </vehicle>
    <vehicle id="veh657" depart="1971.00">
        <route edges="left0A0 A0B0 B0B1 B1B2 B2top1"/>
    </vehicle>
    <vehicle id="veh658" depart="1974.00">
        <route edges="right2C2 C2B2 B2A2 A2left2"/>
    </vehicle>
    <vehicle id="veh659" depart="1977.00">
        <route edges="right2C2 C2B2 B2A2 A2left2"/>
    </vehicle>
    <vehicle id="veh660" depart="1980.00">
        <route edges="left0A0 A0B0 B0C0 C0C1 C1right1"/>
    </vehicle>
    <vehicle id="veh661" depart="1983.00">
        <route edges="top1B2 B2B1 B1C1 C1right1"/>
    </vehicle>
    <vehicle id="veh662" depart="1986.00">
        <route edges="right0C0 C0B0 B0bottom1"/>
    </vehicle>
    <vehicle id="veh663" depart="1989.00">
        <route edges="right2C2 C2C1 C1C0 C0bottom2"/>
    </vehicle>
    <vehicle id="veh664" depart="1992.00">
        <route edges="top0A2 A2A1 A1B1 B1C1 C1right1"/>
    </vehicle>
    <vehicle id="veh665" depart="1995.00">
        <route edges="bottom1B0 B0B1 B1B2 B2A2 A2top0"/>
    </vehicle>
    <vehicle id="veh666" depart="1998.00">
        <route edges="right2C2 C2B2 B2A2 A2A1 A1left1"/>
    </vehicle>
    <vehicle id="veh667" depart="2001.00">
        <route edges="bottom2C0 C0B0 B0A0 A0bottom0"/>
    </vehicle>
    <vehicle id="veh668" depart="2004.00">
        <route edges="right1C1 C1C2 C2top2"/>
    </vehicle>
    <vehicle id="veh669" depart="2007.00">
        <route edges="top2C2 C2C1 C1C0 C0B0 B0A0 A0left0"/>
    </vehicle>
    <vehicle id="veh670" depart="2010.00">
        <route edges="right2C2 C2B2 B2B1 B1B0 B0bottom1"/>
    </vehicle>
    <vehicle id="veh671" depart="2013.00">
        <route edges="right1C1 C1B1 B1A1 A1A2 A2top0"/>
    </vehicle>
    <vehicle id="veh672" depart="2016.00">
        <route edges="bottom0A0 A0B0 B0C0 C0right0"/>
    </vehicle>
    <vehicle id="veh673" depart="2019.00">
        <route edges="bottom1B0 B0A0 A0bottom0"/>
    </vehicle>
    <vehicle id="veh674" depart="2022.00">
        <route edges="left0A0 A0B0 B0C0 C0right0"/>
    </vehicle>
    <vehicle id="veh675" depart="2025.00">
        <route edges="top2C2 C2C1 C1C0 C0B0 B0A0 A0left0"/>
    </vehicle>
    <vehicle id="veh676" depart="2028.00">
        <route edges="left0A0 A0bottom0"/>
    </vehicle>
    <vehicle id="veh677" depart="2031.00">
        <route edges="right0C0 C0B0 B0bottom1"/>
    </vehicle>
    <vehicle id="veh678" depart="2034.00">
        <route edges="left1A1 A1A2 A2left2"/>
    </vehicle>
    <vehicle id="veh679" depart="2037.00">
        <route edges="top0A2 A2B2 B2C2 C2right2"/>
    </vehicle>
    <vehicle id="veh680" depart="2040.00">
        <route edges="left0A0 A0A1 A1A2 A2top0"/>
    </vehicle>
    <vehicle id="veh681" depart="2043.00">
        <route edges="top2C2 C2B2 B2A2 A2top0"/>
    </vehicle>
    <vehicle id="veh682" depart="2046.00">
        <route edges="right2C2 C2B2 B2top1"/>
    </vehicle>
    <vehicle id="veh683" depart="2049.00">
        <route edges="top0A2 A2A1 A1A0 A0left0"/>
    </vehicle>
    <vehicle id="veh684" depart="2052.00">
        <route edges="bottom2C0 C0B0 B0A0 A0left0"/>
    </vehicle>
    <vehicle id="veh685" depart="2055.00">
        <route edges="top2C2 C2B2 B2A2 A2left2"/>
    </vehicle>
    <vehicle id="veh686" depart="2058.00">
        <route edges="left2A2 A2A1 A1A0 A0left0"/>
    </vehicle>
    <vehicle id="veh687" depart="2061.00">
        <route edges="left0A0 A0bottom0"/>
    </vehicle>
    <vehicle id="veh688" depart="2064.00">
        <route edges="right0C0 C0B0 B0A0 A0left0"/>
    </vehicle>
    <vehicle id="veh689" depart="2067.00">
        <route edges="right1C1 C1B1 B1A1 A1A2 A2left2"/>
    </vehicle>
    <vehicle id="veh690" depart="2070.00">
        <route edges="bottom2C0 C0B0 B0bottom1"/>
    </vehicle>
    <vehicle id="veh691" depart="2073.00">
        <route edges="left1A1 A1A2 A2left2"/>
    </vehicle>
    <vehicle id="veh692" depart="2076.00">
        <route edges="top1B2 B2A2 A2left2"/>
    </vehicle>
    <vehicle id="veh693" depart="2079.00">
        <route edges="bottom0A0 A0A1 A1left1"/>
    </vehicle>
    <vehicle id="veh694" depart="2082.00">
        <route edges="left2A2 A2B2 B2C2 C2top2"/>
    </vehicle>
    <vehicle id="veh695" depart="2085.00">
        <route edges="bottom2C0 C0C1 C1C2 C2right2"/>
    </vehicle>
    <vehicle id="veh696" depart="2088.00">
        <route edges="left2A2 A2top0"/>
    </vehicle>
    <vehicle id="veh697" depart="2091.00">
        <route edges="bottom0A0 A0A1 A1A2 A2B2 B2top1"/>
    </vehicle>
    <vehicle id="veh698" depart="2094.00">
        <route edges="right1C1 C1C0 C0bottom2"/>
    </vehicle>
    <vehicle id="veh699" depart="2097.00">
        <route edges="left0A0 A0B0 B0C0 C0C1 C1C2 C2top2"/>
    </vehicle>
    <vehicle id="veh700" depart="2100.00">
        <route edges="top1B2 B2C2 C2top2"/>
    </vehicle>
    <vehicle id="veh701" depart="2103.00">
        <route edges="left2A2 A2B2 B2C2 C2right2"/>
    </vehicle>
    <vehicle id="veh702" depart="2106.00">
        <route edges="right2C2 C2B2 B2A2 A2A1 A1left1"/>
    </vehicle>
    <vehicle id="veh703" depart="2109.00">
        <route edges="bottom0A0 A0A1 A1left1"/>
    </vehicle>
    <vehicle id="veh704" depart="2112.00">
        <route edges="bottom1B0 B0A0 A0bottom0"/>
    </vehicle>
    <vehicle id="veh705" depart="2115.00">
        <route edges="left1A1 A1B1 B1C1 C1right1"/>
    </vehicle>
    <vehicle id="veh706" depart="2118.00">
        <route edges="left0A0 A0B0 B0B1 B1B2 B2top1"/>
    </vehicle>
    <vehicle id="veh707" depart="2121.00">
        <route edges="bottom0A0 A0A1 A1left1"/>
    </vehicle>
    <vehicle id="veh708" depart="2124.00">
        <route edges="top2C2 C2C1 C1B1 B1A1 A1A0 A0bottom0"/>
    </vehicle>
    <vehicle id="veh709" depart="2127.00">
        <route edges="right0C0 C0C1 C1right1"/>
    </vehicle>
    <vehicle id="veh710" depart="2130.00">
        <route edges="top0A2 A2A1 A1A0 A0B0 B0C0 C0right0"/>
    </vehicle>
    <vehicle id="veh711" depart="2133.00">
        <route edges="left1A1 A1B1 B1C1 C1right1"/>
    </vehicle>
    <vehicle id="veh712" depart="2136.00">
        <route edges="top0A2 A2A1 A1B1 B1C1 C1right1"/>
    </vehicle>
    <vehicle id="veh713" depart="2139.00">
        <route edges="top2C2 C2C1 C1C0 C0B0 B0A0 A0left0"/>
    </vehicle>
    <vehicle id="veh714" depart="2142.00">
        <route edges="top2C2 C2B2 B2A2 A2top0"/>
    </vehicle>
    <vehicle id="veh715" depart="2145.00">
        <route edges="right2C2 C2B2 B2A2 A2left2"/>
    </vehicle>
    <vehicle id="veh716" depart="2148.00">
        <route edges="top1B2 B2B1 B1B0 B0A0 A0bottom0"/>
    </vehicle>
    <vehicle id="veh717" depart="2151.00">
        <route edges="right0C0 C0B0 B0A0 A0A1 A1left1"/>
    </vehicle>
    <vehicle id="veh718" depart="2154.00">
        <route edges="left1A1 A1A2 A2top0"/>
    </vehicle>
    <vehicle id="veh719" depart="2157.00">
        <route edges="left1A1 A1B1 B1C1 C1C0 C0bottom2"/>
    </vehicle>
    <vehicle id="veh720" depart="2160.00">
        <route edges="left1A1 A1A2 A2left2"/>
    </vehicle>
    <vehicle id="veh721" depart="2163.00">
        <route edges="top1B2 B2A2 A2left2"/>
    </vehicle>
    <vehicle id="veh722" depart="2166.00">
        <route edges="bottom1B0 B0B1 B1B2 B2A2 A2top0"/>
    </vehicle>
    <vehicle id="veh723" depart="2169.00">
        <route edges="right2C2 C2B2 B2A2 A2A1 A1left1"/>
    </vehicle>
    <vehicle id="veh724" depart="2172.00">
        <route edges="right2C2 C2B2 B2top1"/>
    </vehicle>
    <vehicle id="veh725" depart="2175.00">
        <route edges="right2C2 C2B2 B2A2 A2A1 A1left1"/>
    </vehicle>
    <vehicle id="veh726" depart="2178.00">
        <route edges="bottom1B0 B0A0 A0left0"/>
    </vehicle>
    <vehicle id="veh727" depart="2181.00">
        <route edges="left1A1 A1B1 B1B0 B0bottom1"/>
    </vehicle>
    <vehicle id="veh728" depart="2184.00">
        <route edges="bottom0A0 A0A1 A1A2 A2B2 B2top1"/>
    </vehicle>
    <vehicle id="veh729" depart="2187.00">
        <route edges="left1A1 A1A2 A2left2"/>
    </vehicle>
    <vehicle id="veh730" depart="2190.00">
        <route edges="right0C0 C0C1 C1C2 C2top2"/>
    </vehicle>
    <vehicle id="veh731" depart="2193.00">
        <route edges="bottom2C0 C0C1 C1C2 C2right2"/>
    </vehicle>
    <vehicle id="veh732" depart="2196.00">
        <route edges="left0A0 A0B0 B0C0 C0C1 C1right1"/>
    </vehicle>
    <vehicle id="veh733" depart="2199.00">
        <route edges="bottom1B0 B0B1 B1B2 B2C2 C2top2"/>
    </vehicle>
    <vehicle id="veh734" depart="2202.00">
        <route edges="left2A2 A2B2 B2C2 C2top2"/>
    </vehicle>
    <vehicle id="veh735" depart="2205.00">
        <route edges="bottom2C0 C0B0 B0A0 A0A1 A1A2 A2top0"/>
    </vehicle>
    <vehicle id="veh736" depart="2208.00">
        <route edges="right2C2 C2B2 B2A2 A2A1 A1left1"/>
    </vehicle>
    <vehicle id="veh737" depart="2211.00">
        <route edges="left0A0 A0B0 B0C0 C0right0"/>
    </vehicle>
    <vehicle id="veh738" depart="2214.00">
        <route edges="top2C2 C2B2 B2A2 A2left2"/>
    </vehicle>
    <vehicle id="veh739" depart="2217.00">
        <route edges="bottom2C0 C0B0 B0A0 A0A1 A1A2 A2top0"/>
    </vehicle>
    <vehicle id="veh740" depart="2220.00">
        <route edges="top2C2 C2C1 C1C0 C0B0 B0A0 A0left0"/>
    </vehicle>
    <vehicle id="veh741" depart="2223.00">
        <route edges="right1C1 C1B1 B1A1 A1A2 A2top0"/>
    </vehicle>
    <vehicle id="veh742" depart="2226.00">
        <route edges="right1C1 C1B1 B1A1 A1left1"/>
    </vehicle>
    <vehicle id="veh743" depart="2229.00">
        <route edges="right1C1 C1C2 C2right2"/>
    </vehicle>
    <vehicle id="veh744" depart="2232.00">
        <route edges="top1B2 B2B1 B1B0 B0C0 C0bottom2"/>
    </vehicle>
    <vehicle id="veh745" depart="2235.00">
        <route edges="right0C0 C0B0 B0B1 B1B2 B2top1"/>
    </vehicle>
    <vehicle id="veh746" depart="2238.00">
        <route edges="bottom1B0 B0B1 B1B2 B2C2 C2right2"/>
    </vehicle>
    <vehicle id="veh747" depart="2241.00">
        <route edges="right2C2 C2B2 B2B1 B1B0 B0bottom1"/>
    </vehicle>
    <vehicle id="veh748" depart="2244.00">
        <route edges="right1C1 C1B1 B1B0 B0bottom1"/>
    </vehicle>
    <vehicle id="veh749" depart="2247.00">
        <route edges="right1C1 C1B1 B1B2 B2top1"/>
    </vehicle>
    <vehicle id="veh750" depart="2250.00">
        <route edges="right0C0 C0B0 B0A0 A0bottom0"/>
    </vehicle>
    <vehicle id="veh751" depart="2253.00">
        <route edges="right1C1 C1B1 B1B0 B0bottom1"/>
    </vehicle>
    <vehicle id="veh752" depart="2256.00">
        <route edges="right1C1 C1C0 C0bottom2"/>
    </vehicle>
    <vehicle id="veh753" depart="2259.00">
        <route edges="top2C2 C2C1 C1C0 C0B0 B0A0 A0left0"/>
    </vehicle>
    <vehicle id="veh754" depart="2262.00">
        <route edges="left2A2 A2B2 B2C2 C2top2"/>
    </vehicle>
    <vehicle id="veh755" depart="2265.00">
        <route edges="right2C2 C2B2 B2A2 A2left2"/>
    </vehicle>
    <vehicle id="veh756" depart="2268.00">
        <route edges="right2C2 C2top2"/>
    </vehicle>
    <vehicle id="veh757" depart="2271.00">
        <route edges="left1A1 A1B1 B1C1 C1C2 C2right2"/>
    </vehicle>
    <vehicle id="veh758" depart="2274.00">
        <route edges="bottom1B0 B0B1 B1B2 B2C2 C2top2"/>
    </vehicle>
    <vehicle id="veh759" depart="2277.00">
        <route edges="left2A2 A2A1 A1left1"/>
    </vehicle>
    <vehicle id="veh760" depart="2280.00">
        <route edges="top1B2 B2B1 B1B0 B0C0 C0bottom2"/>
    </vehicle>
    <vehicle id="veh761" depart="2283.00">
        <route edges="top2C2 C2C1 C1right1"/>
    </vehicle>
    <vehicle id="veh762" depart="2286.00">
        <route edges="top0A2 A2B2 B2top1"/>
    </vehicle>
    <vehicle id="veh763" depart="2289.00">
        <route edges="top2C2 C2C1 C1B1 B1A1 A1A0 A0bottom0"/>
    </vehicle>
    <vehicle id="veh764" depart="2292.00">
        <route edges="top1B2 B2B1 B1B0 B0C0 C0right0"/>
    </vehicle>
    <vehicle id="veh765" depart="2295.00">
        <route edges="bottom2C0 C0C1 C1right1"/>
    </vehicle>
    <vehicle id="veh766" depart="2298.00">
        <route edges="left2A2 A2B2 B2top1"/>
    </vehicle>
    <vehicle id="veh767" depart="2301.00">
        <route edges="top1B2 B2B1 B1A1 A1left1"/>
    </vehicle>
    <vehicle id="veh768" depart="2304.00">
        <route edges="left0A0 A0B0 B0C0 C0bottom2"/>
    </vehicle>
    <vehicle id="veh769" depart="2307.00">
        <route edges="bottom0A0 A0A1 A1A2 A2B2 B2top1"/>
    </vehicle>
    <vehicle id="veh770" depart="2310.00">
        <route edges="top0A2 A2A1 A1A0 A0B0 B0bottom1"/>
    </vehicle>
    <vehicle id="veh771" depart="2313.00">
        <route edges="bottom2C0 C0C1 C1right1"/>
    </vehicle>
    <vehicle id="veh772" depart="2316.00">
        <route edges="top1B2 B2B1 B1C1 C1right1"/>
    </vehicle>
    <vehicle id="veh773" depart="2319.00">
        <route edges="right0C0 C0C1 C1C2 C2right2"/>
    </vehicle>
    <vehicle id="veh774" depart="2322.00">
        <route edges="top0A2 A2A1 A1A0 A0left0"/>
    </vehicle>
    <vehicle id="veh775" depart="2325.00">
        <route edges="left1A1 A1A0 A0left0"/>
    </vehicle>
    <vehicle id="veh776" depart="2328.00">
        <route edges="bottom0A0 A0A1 A1A2 A2top0"/>
    </vehicle>
    <vehicle id="veh777" depart="2331.00">
        <route edges="top1B2 B2C2 C2right2"/>
    </vehicle>
    <vehicle id="veh778" depart="2334.00">
        <route edges="bottom1B0 B0B1 B1A1 A1left1"/>
    </vehicle>
    <vehicle id="veh779" depart="2337.00">
        <route edges="left1A1 A1B1 B1C1 C1C2 C2right2"/>
    </vehicle>
    <vehicle id="veh780" depart="2340.00">
        <route edges="right1C1 C1C2 C2right2"/>
    </vehicle>
    <vehicle id="veh781" depart="2343.00">
        <route edges="bottom0A0 A0A1 A1B1 B1C1 C1C2 C2top2"/>
    </vehicle>
    <vehicle id="veh782" depart="2346.00">
        <route edges="top1B2 B2B1 B1B0 B0C0 C0right0"/>
    </vehicle>
    <vehicle id="veh783" depart="2349.00">
        <route edges="bottom2C0 C0right0"/>
    </vehicle>
    <vehicle id="veh784" depart="2352.00">
        <route edges="left2A2 A2A1 A1A0 A0bottom0"/>
    </vehicle>
    <vehicle id="veh785" depart="2355.00">
        <route edges="left1A1 A1A2 A2left2"/>
    </vehicle>
    <vehicle id="veh786" depart="2358.00">
        <route edges="right1C1 C1B1 B1A1 A1A2 A2left2"/>
    </vehicle>
    <vehicle id="veh787" depart="2361.00">
        <route edges="right1C1 C1C0 C0right0"/>
    </vehicle>
    <vehicle id="veh788" depart="2364.00">
        <route edges="bottom2C0 C0B0 B0A0 A0left0"/>
    </vehicle>
    <vehicle id="veh789" depart="2367.00">
        <route edges="right2C2 C2B2 B2B1 B1B0 B0bottom1"/>
    </vehicle>
    <vehicle id="veh790" depart="2370.00">
        <route edges="bottom1B0 B0A0 A0left0"/>
    </vehicle>
    <vehicle id="veh791" depart="2373.00">
        <route edges="top2C2 C2C1 C1C0 C0bottom2"/>
    </vehicle>
    <vehicle id="veh792" depart="2376.00">
        <route edges="top2C2 C2C1 C1C0 C0right0"/>
    </vehicle>
    <vehicle id="veh793" depart="2379.00">
        <route edges="right2C2 C2B2 B2A2 A2top0"/>
    </vehicle>
    <vehicle id="veh794" depart="2382.00">
        <route edges="left0A0 A0A1 A1A2 A2top0"/>
    </vehicle>
    <vehicle id="veh795" depart="2385.00">
        <route edges="bottom1B0 B0C0 C0bottom2"/>
    </vehicle>
    <vehicle id="veh796" depart="2388.00">
        <route edges="left2A2 A2B2 B2C2 C2C1 C1right1"/>
    </vehicle>
    <vehicle id="veh797" depart="2391.00">
        <route edges="left1A1 A1B1 B1B0 B0bottom1"/>
    </vehicle>
    <vehicle id="veh798" depart="2394.00">
        <route edges="right0C0 C0C1 C1C2 C2top2"/>
    </vehicle>
    <vehicle id="veh799" depart="2397.00">
        <route edges="left1A1 A1B1 B1C1 C1C0 C0right0"/>
    </vehicle>
    <vehicle id="veh800" depart="2400.00">
        <route edges="bottom2C0 C0C1 C1C2 C2B2 B2top1"/>
    </vehicle>
    <vehicle id="veh801" depart="2403.00">
        <route edges="left0A0 A0A1 A1A2 A2B2 B2C2 C2right2"/>
    </vehicle>
    <vehicle id="veh802" depart="2406.00">
        <route edges="left0A0 A0A1 A1A2 A2B2 B2C2 C2right2"/>
    </vehicle>
    <vehicle id="veh803" depart="2409.00">
        <route edges="right2C2 C2B2 B2B1 B1B0 B0bottom1"/>
    </vehicle>
    <vehicle id="veh804" depart="2412.00">
        <route edges="top2C2 C2B2 B2A2 A2top0"/>
    </vehicle>
    <vehicle id="veh805" depart="2415.00">
        <route edges="right2C2 C2C1 C1C0 C0bottom2"/>
    </vehicle>
    <vehicle id="veh806" depart="2418.00">
        <route edges="left2A2 A2A1 A1A0 A0bottom0"/>
    </vehicle>
    <vehicle id="veh807" depart="2421.00">
        <route edges="left2A2 A2B2 B2C2 C2top2"/>
    </vehicle>
    <vehicle id="veh808" depart="2424.00">
        <route edges="left0A0 A0B0 B0C0 C0right0"/>
    </vehicle>
    <vehicle id="veh809" depart="2427.00">
        <route edges="right2C2 C2B2 B2A2 A2A1 A1left1"/>
    </vehicle>
    <vehicle id="veh810" depart="2430.00">
        <route edges="left1A1 A1A0 A0left0"/>
    </vehicle>
    <vehicle id="veh811" depart="2433.00">
        <route edges="top1B2 B2A2 A2left2"/>
    </vehicle>
    <vehicle id="veh812" depart="2436.00">
        <route edges="left2A2 A2top0"/>
    </vehicle>
    <vehicle id="veh813" depart="2439.00">
        <route edges="top0A2 A2B2 B2C2 C2right2"/>
    </vehicle>
    <vehicle id="veh814" depart="2442.00">
        <route edges="right1C1 C1B1 B1B2 B2top1"/>
    </vehicle>
    <vehicle id="veh815" depart="2445.00">
        <route edges="bottom1B0 B0B1 B1B2 B2C2 C2right2"/>
    </vehicle>
    <vehicle id="veh816" depart="2448.00">
        <route edges="bottom1B0 B0B1 B1B2 B2A2 A2top0"/>
    </vehicle>
    <vehicle id="veh817" depart="2451.00">
        <route edges="left1A1 A1B1 B1C1 C1C0 C0right0"/>
    </vehicle>
    <vehicle id="veh818" depart="2454.00">
        <route edges="right2C2 C2B2 B2A2 A2top0"/>
    </vehicle>
    <vehicle id="veh819" depart="2457.00">
        <route edges="top1B2 B2C2 C2top2"/>
    </vehicle>
    <vehicle id="veh820" depart="2460.00">
        <route edges="bottom0A0 A0B0 B0C0 C0bottom2"/>
    </vehicle>
    <vehicle id="veh821" depart="2463.00">
        <route edges="left2A2 A2top0"/>
    </vehicle>
    <vehicle id="veh822" depart="2466.00">
        <route edges="right2C2 C2C1 C1C0 C0bottom2"/>
    </vehicle>
    <vehicle id="veh823" depart="2469.00">
        <route edges="top2C2 C2B2 B2A2 A2top0"/>
    </vehicle>
    <vehicle id="veh824" depart="2472.00">
        <route edges="top0A2 A2B2 B2C2 C2C1 C1C0 C0bottom2"/>
    </vehicle>
    <vehicle id="veh825" depart="2475.00">
        <route edges="right2C2 C2top2"/>
    </vehicle>
    <vehicle id="veh826" depart="2478.00">
        <route edges="bottom0A0 A0B0 B0bottom1"/>
    </vehicle>
    <vehicle id="veh827" depart="2481.00">
        <route edges="left1A1 A1B1 B1C1 C1C0 C0bottom2"/>
    </vehicle>
    <vehicle id="veh828" depart="2484.00">
        <route edges="bottom2C0 C0C1 C1C2 C2top2"/>
    </vehicle>
    <vehicle id="veh829" depart="2487.00">
        <route edges="bottom2C0 C0B0 B0A0 A0A1 A1A2 A2top0"/>
    </vehicle>
    <vehicle id="veh830" depart="2490.00">
        <route edges="bottom1B0 B0B1 B1B2 B2A2 A2top0"/>
    </vehicle>
    <vehicle id="veh831" depart="2493.00">
        <route edges="right2C2 C2C1 C1C0 C0B0 B0A0 A0left0"/>
    </vehicle>
    <vehicle id="veh832" depart="2496.00">
        <route edges="bottom1B0 B0C0 C0bottom2"/>
    </vehicle>
    <vehicle id="veh833" depart="2499.00">
        <route edges="right1C1 C1C0 C0right0"/>
    </vehicle>
    <vehicle id="veh834" depart="2502.00">
        <route edges="left0A0 A0B0 B0C0 C0C1 C1right1"/>
    </vehicle>
    <vehicle id="veh835" depart="2505.00">
        <route edges="right2C2 C2C1 C1right1"/>
    </vehicle>
    <vehicle id="veh836" depart="2508.00">
        <route edges="bottom0A0 A0A1 A1A2 A2B2 B2C2 C2right2"/>
    </vehicle>
    <vehicle id="veh837" depart="2511.00">
        <route edges="top2C2 C2right2"/>
    </vehicle>
    <vehicle id="veh838" depart="2514.00">
        <route edges="bottom0A0 A0A1 A1A2 A2top0"/>
    </vehicle>
    <vehicle id="veh839" depart="2517.00">
        <route edges="right0C0 C0B0 B0B1 B1B2 B2top1"/>
    </vehicle>
    <vehicle id="veh840" depart="2520.00">
        <route edges="bottom1B0 B0B1 B1C1 C1right1"/>
    </vehicle>
    <vehicle id="veh841" depart="2523.00">
        <route edges="left0A0 A0B0 B0B1 B1B2 B2top1"/>
    </vehicle>
    <vehicle id="veh842" depart="2526.00">
        <route edges="bottom1B0 B0B1 B1B2 B2top1"/>
    </vehicle>
    <vehicle id="veh843" depart="2529.00">
        <route edges="bottom1B0 B0A0 A0left0"/>
    </vehicle>
    <vehicle id="veh844" depart="2532.00">
        <route edges="right0C0 C0B0 B0B1 B1B2 B2A2 A2left2"/>
    </vehicle>
    <vehicle id="veh845" depart="2535.00">
        <route edges="top0A2 A2A1 A1left1"/>
    </vehicle>
    <vehicle id="veh846" depart="2538.00">
        <route edges="left1A1 A1A0 A0bottom0"/>
    </vehicle>
    <vehicle id="veh847" depart="2541.00">
        <route edges="bottom2C0 C0B0 B0bottom1"/>
    </vehicle>
    <vehicle id="veh848" depart="2544.00">
        <route edges="right0C0 C0B0 B0bottom1"/>
    </vehicle>
    <vehicle id="veh849" depart="2547.00">
        <route edges="top1B2 B2B1 B1B0 B0A0 A0left0"/>
    </vehicle>
    <vehicle id="veh850" depart="2550.00">
        <route edges="top1B2 B2B1 B1B0 B0A0 A0left0"/>
    </vehicle>
    <vehicle id="veh851" depart="2553.00">
        <route edges="top2C2 C2B2 B2top1"/>
    </vehicle>
    <vehicle id="veh852" depart="2556.00">
        <route edges="left1A1 A1B1 B1C1 C1C0 C0bottom2"/>
    </vehicle>
    <vehicle id="veh853" depart="2559.00">
        <route edges="top1B2 B2C2 C2top2"/>
    </vehicle>
    <vehicle id="veh854" depart="2562.00">
        <route edges="left1A1 A1A0 A0bottom0"/>
    </vehicle>
    <vehicle id="veh855" depart="2565.00">
        <route edges="bottom1B0 B0B1 B1C1 C1right1"/>
    </vehicle>
    <vehicle id="veh856" depart="2568.00">
        <route edges="right2C2 C2C1 C1C0 C0right0"/>
    </vehicle>
    <vehicle id="veh857" depart="2571.00">
        <route edges="bottom1B0 B0B1 B1B2 B2top1"/>
    </vehicle>
    <vehicle id="veh858" depart="2574.00">
        <route edges="bottom0A0 A0left0"/>
    </vehicle>
    <vehicle id="veh859" depart="2577.00">
        <route edges="left0A0 A0B0 B0C0 C0C1 C1C2 C2top2"/>
    </vehicle>
    <vehicle id="veh860" depart="2580.00">
        <route edges="right1C1 C1C2 C2right2"/>
    </vehicle>
    <vehicle id="veh861" depart="2583.00">
        <route edges="bottom0A0 A0A1 A1A2 A2top0"/>
    </vehicle>
    <vehicle id="veh862" depart="2586.00">
        <route edges="bottom0A0 A0A1 A1A2 A2left2"/>
    </vehicle>
    <vehicle id="veh863" depart="2589.00">
        <route edges="bottom1B0 B0B1 B1B2 B2C2 C2top2"/>
    </vehicle>
    <vehicle id="veh864" depart="2592.00">
        <route edges="left0A0 A0B0 B0bottom1"/>
    </vehicle>
    <vehicle id="veh865" depart="2595.00">
        <route edges="right1C1 C1C2 C2right2"/>
    </vehicle>
    <vehicle id="veh866" depart="2598.00">
        <route edges="top2C2 C2B2 B2top1"/>
    </vehicle>
    <vehicle id="veh867" depart="2601.00">
        <route edges="left2A2 A2B2 B2C2 C2right2"/>
    </vehicle>
    <vehicle id="veh868" depart="2604.00">
        <route edges="left1A1 A1A2 A2left2"/>
    </vehicle>
    <vehicle id="veh869" depart="2607.00">
        <route edges="right2C2 C2B2 B2A2 A2left2"/>
    </vehicle>
    <vehicle id="veh870" depart="2610.00">
        <route edges="left1A1 A1B1 B1B0 B0bottom1"/>
    </vehicle>
    <vehicle id="veh871" depart="2613.00">
        <route edges="left2A2 A2top0"/>
    </vehicle>
    <vehicle id="veh872" depart="2616.00">
        <route edges="left2A2 A2B2 B2B1 B1B0 B0bottom1"/>
    </vehicle>
    <vehicle id="veh873" depart="2619.00">
        <route edges="bottom0A0 A0A1 A1A2 A2B2 B2C2 C2right2"/>
    </vehicle>
    <vehicle id="veh874" depart="2622.00">
        <route edges="bottom0A0 A0A1 A1A2 A2B2 B2top1"/>
    </vehicle>
    <vehicle id="veh875" depart="2625.00">
        <route edges="right0C0 C0B0 B0A0 A0A1 A1A2 A2top0"/>
    </vehicle>
    <vehicle id="veh876" depart="2628.00">
        <route edges="bottom2C0 C0B0 B0A0 A0left0"/>
    </vehicle>
    <vehicle id="veh877" depart="2631.00">
        <route edges="left1A1 A1A2 A2left2"/>
    </vehicle>
    <vehicle id="veh878" depart="2634.00">
        <route edges="left2A2 A2A1 A1left1"/>
    </vehicle>
    <vehicle id="veh879" depart="2637.00">
        <route edges="right2C2 C2B2 B2B1 B1B0 B0bottom1"/>
    </vehicle>
    <vehicle id="veh880" depart="2640.00">
        <route edges="bottom0A0 A0A1 A1A2 A2top0"/>
    </vehicle>
    <vehicle id="veh881" depart="2643.00">
        <route edges="top2C2 C2C1 C1B1 B1A1 A1A0 A0bottom0"/>
    </vehicle>
    <vehicle id="veh882" depart="2646.00">
        <route edges="right1C1 C1C2 C2top2"/>
    </vehicle>
    <vehicle id="veh883" depart="2649.00">
        <route edges="left1A1 A1B1 B1C1 C1C0 C0bottom2"/>
    </vehicle>
    <vehicle id="veh884" depart="2652.00">
        <route edges="left1A1 A1A2 A2left2"/>
    </vehicle>
    <vehicle id="veh885" depart="2655.00">
        <route edges="right1C1 C1C0 C0bottom2"/>
    </vehicle>
    <vehicle id="veh886" depart="2658.00">
        <route edges="left0A0 A0B0 B0bottom1"/>
    </vehicle>
    <vehicle id="veh887" depart="2661.00">
        <route edges="right0C0 C0C1 C1right1"/>
    </vehicle>
    <vehicle id="veh888" depart="2664.00">
        <route edges="bottom0A0 A0left0"/>
    </vehicle>
    <vehicle id="veh889" depart="2667.00">
        <route edges="left0A0 A0A1 A1A2 A2left2"/>
    </vehicle>
    <vehicle id="veh890" depart="2670.00">
        <route edges="top0A2 A2A1 A1A0 A0B0 B0bottom1"/>
    </vehicle>
    <vehicle id="veh891" depart="2673.00">
        <route edges="top1B2 B2A2 A2top0"/>
    </vehicle>
    <vehicle id="veh892" depart="2676.00">
        <route edges="left0A0 A0B0 B0C0 C0right0"/>
    </vehicle>
    <vehicle id="veh893" depart="2679.00">
        <route edges="bottom1B0 B0B1 B1B2 B2C2 C2top2"/>
    </vehicle>
    <vehicle id="veh894" depart="2682.00">
        <route edges="top0A2 A2left2"/>
    </vehicle>
    <vehicle id="veh895" depart="2685.00">
        <route edges="left0A0 A0B0 B0C0 C0C1 C1right1"/>
    </vehicle>
    <vehicle id="veh896" depart="2688.00">
        <route edges="top0A2 A2B2 B2C2 C2C1 C1C0 C0bottom2"/>
    </vehicle>
    <vehicle id="veh897" depart="2691.00">
        <route edges="bottom0A0 A0A1 A1B1 B1C1 C1right1"/>
    </vehicle>
    <vehicle id="veh898" depart="2694.00">
        <route edges="bottom0A0 A0B0 B0C0 C0bottom2"/>
    </vehicle>
    <vehicle id="veh899" depart="2697.00">
        <route edges="right0C0 C0C1 C1C2 C2top2"/>
    </vehicle>
    <vehicle id="veh900" depart="2700.00">
        <route edges="right1C1 C1B1 B1A1 A1A0 A0bottom0"/>
    </vehicle>
    <vehicle id="veh901" depart="2703.00">
        <route edges="top2C2 C2C1 C1right1"/>
    </vehicle>
    <vehicle id="veh902" depart="2706.00">
        <route edges="right0C0 C0B0 B0A0 A0bottom0"/>
    </vehicle>
    <vehicle id="veh903" depart="2709.00">
        <route edges="right2C2 C2B2 B2B1 B1B0 B0bottom1"/>
    </vehicle>
    <vehicle id="veh904" depart="2712.00">
        <route edges="right2C2 C2top2"/>
    </vehicle>
    <vehicle id="veh905" depart="2715.00">
        <route edges="top1B2 B2B1 B1B0 B0A0 A0bottom0"/>
    </vehicle>
    <vehicle id="veh906" depart="2718.00">
        <route edges="top0A2 A2A1 A1A0 A0B0 B0bottom1"/>
    </vehicle>
    <vehicle id="veh907" depart="2721.00">
        <route edges="left2A2 A2B2 B2B1 B1B0 B0bottom1"/>
    </vehicle>
    <vehicle id="veh908" depart="2724.00">
        <route edges="bottom1B0 B0B1 B1B2 B2A2 A2left2"/>
    </vehicle>
    <vehicle id="veh909" depart="2727.00">
        <route edges="right2C2 C2B2 B2A2 A2A1 A1A0 A0bottom0"/>
    </vehicle>
    <vehicle id="veh910" depart="2730.00">
        <route edges="bottom1B0 B0B1 B1B2 B2C2 C2right2"/>
    </vehicle>
    <vehicle id="veh911" depart="2733.00">
        <route edges="right1C1 C1B1 B1B2 B2top1"/>
    </vehicle>
    <vehicle id="veh912" depart="2736.00">
        <route edges="bottom1B0 B0A0 A0left0"/>
    </vehicle>
    <vehicle id="veh913" depart="2739.00">
        <route edges="left0A0 A0B0 B0C0 C0C1 C1C2 C2top2"/>
    </vehicle>
    <vehicle id="veh914" depart="2742.00">
        <route edges="right0C0 C0C1 C1C2 C2top2"/>
    </vehicle>
    <vehicle id="veh915" depart="2745.00">
        <route edges="bottom2C0 C0B0 B0A0 A0A1 A1A2 A2top0"/>
    </vehicle>
    <vehicle id="veh916" depart="2748.00">
        <route edges="right0C0 C0C1 C1C2 C2right2"/>
    </vehicle>
    <vehicle id="veh917" depart="2751.00">
        <route edges="bottom1B0 B0B1 B1B2 B2C2 C2right2"/>
    </vehicle>
    <vehicle id="veh918" depart="2754.00">
        <route edges="left2A2 A2A1 A1A0 A0bottom0"/>
    </vehicle>
    <vehicle id="veh919" depart="2757.00">
        <route edges="left2A2 A2top0"/>
    </vehicle>
    <vehicle id="veh920" depart="2760.00">
        <route edges="right2C2 C2top2"/>
    </vehicle>
    <vehicle id="veh921" depart="2763.00">
        <route edges="left2A2 A2B2 B2B1 B1B0 B0C0 C0right0"/>
    </vehicle>
    <vehicle id="veh922" depart="2766.00">
        <route edges="left1A1 A1B1 B1C1 C1right1"/>
    </vehicle>
    <vehicle id="veh923" depart="2769.00">
        <route edges="bottom1B0 B0C0 C0right0"/>
    </vehicle>
    <vehicle id="veh924" depart="2772.00">
        <route edges="bottom1B0 B0C0 C0bottom2"/>
    </vehicle>
    <vehicle id="veh925" depart="2775.00">
        <route edges="bottom2C0 C0B0 B0A0 A0A1 A1A2 A2top0"/>
    </vehicle>
    <vehicle id="veh926" depart="2778.00">
        <route edges="bottom1B0 B0B1 B1B2 B2A2 A2top0"/>
    </vehicle>
    <vehicle id="veh927" depart="2781.00">
        <route edges="right1C1 C1B1 B1B2 B2top1"/>
    </vehicle>
    <vehicle id="veh928" depart="2784.00">
        <route edges="left1A1 A1B1 B1B2 B2top1"/>
    </vehicle>
    <vehicle id="veh929" depart="2787.00">
        <route edges="top1B2 B2A2 A2top0"/>
    </vehicle>
    <vehicle id="veh930" depart="2790.00">
        <route edges="right0C0 C0B0 B0bottom1"/>
    </vehicle>
    <vehicle id="veh931" depart="2793.00">
        <route edges="top2C2 C2B2 B2A2 A2left2"/>
    </vehicle>
    <vehicle id="veh932" depart="2796.00">
        <route edges="right2C2 C2B2 B2A2 A2A1 A1left1"/>
    </vehicle>
    <vehicle id="veh933" depart="2799.00">
        <route edges="left0A0 A0B0 B0C0 C0right0"/>
    </vehicle>
    <vehicle id="veh934" depart="2802.00">
        <route edges="right0C0 C0B0 B0B1 B1B2 B2A2 A2left2"/>
    </vehicle>
    <vehicle id="veh935" depart="2805.00">
        <route edges="bottom0A0 A0A1 A1B1 B1C1 C1right1"/>
    </vehicle>
    <vehicle id="veh936" depart="2808.00">
        <route edges="left1A1 A1B1 B1C1 C1C0 C0right0"/>
    </vehicle>
    <vehicle id="veh937" depart="2811.00">
        <route edges="left2A2 A2B2 B2C2 C2C1 C1C0 C0bottom2"/>
    </vehicle>
    <vehicle id="veh938" depart="2814.00">
        <route edges="right0C0 C0C1 C1C2 C2top2"/>
    </vehicle>
    <vehicle id="veh939" depart="2817.00">
        <route edges="top1B2 B2B1 B1B0 B0bottom1"/>
    </vehicle>
    <vehicle id="veh940" depart="2820.00">
        <route edges="left2A2 A2A1 A1left1"/>
    </vehicle>
    <vehicle id="veh941" depart="2823.00">
        <route edges="top0A2 A2A1 A1A0 A0left0"/>
    </vehicle>
    <vehicle id="veh942" depart="2826.00">
        <route edges="left0A0 A0A1 A1A2 A2B2 B2C2 C2right2"/>
    </vehicle>
    <vehicle id="veh943" depart="2829.00">
        <route edges="bottom0A0 A0B0 B0C0 C0right0"/>
    </vehicle>
    <vehicle id="veh944" depart="2832.00">
        <route edges="right0C0 C0B0 B0B1 B1B2 B2top1"/>
    </vehicle>
    <vehicle id="veh945" depart="2835.00">
        <route edges="top2C2 C2C1 C1right1"/>
    </vehicle>
    <vehicle id="veh946" depart="2838.00">
        <route edges="top0A2 A2A1 A1A0 A0left0"/>
    </vehicle>
    <vehicle id="veh947" depart="2841.00">
        <route edges="top0A2 A2A1 A1left1"/>
    </vehicle>
    <vehicle id="veh948" depart="2844.00">
        <route edges="bottom2C0 C0C1 C1C2 C2B2 B2top1"/>
    </vehicle>
    <vehicle id="veh949" depart="2847.00">
        <route edges="right1C1 C1B1 B1A1 A1A0 A0left0"/>
    </vehicle>
    <vehicle id="veh950" depart="2850.00">
        <route edges="top0A2 A2B2 B2top1"/>
    </vehicle>
    <vehicle id="veh951" depart="2853.00">
        <route edges="top1B2 B2C2 C2top2"/>
    </vehicle>
    <vehicle id="veh952" depart="2856.00">
        <route edges="right2C2 C2B2 B2A2 A2top0"/>
    </vehicle>
    <vehicle id="veh953" depart="2859.00">
        <route edges="top2C2 C2C1 C1C0 C0right0"/>
    </vehicle>
    <vehicle id="veh954" depart="2862.00">
        <route edges="left0A0 A0A1 A1A2 A2B2 B2C2 C2right2"/>
    </vehicle>
    <vehicle id="veh955" depart="2865.00">
        <route edges="right2C2 C2B2 B2A2 A2left2"/>
    </vehicle>
    <vehicle id="veh956" depart="2868.00">
        <route edges="bottom2C0 C0B0 B0A0 A0bottom0"/>
    </vehicle>
    <vehicle id="veh957" depart="2871.00">
        <route edges="right0C0 C0B0 B0B1 B1B2 B2A2 A2left2"/>
    </vehicle>
    <vehicle id="veh958" depart="2874.00">
        <route edges="left0A0 A0A1 A1A2 A2left2"/>
    </vehicle>
    <vehicle id="veh959" depart="2877.00">
        <route edges="left0A0 A0A1 A1A2 A2left2"/>
    </vehicle>
    <vehicle id="veh960" depart="2880.00">
        <route edges="left0A0 A0B0 B0B1 B1B2 B2top1"/>
    </vehicle>
    <vehicle id="veh961" depart="2883.00">
        <route edges="top1B2 B2B1 B1B0 B0A0 A0left0"/>
    </vehicle>
    <vehicle id="veh962" depart="2886.00">
        <route edges="top1B2 B2C2 C2right2"/>
    </vehicle>
    <vehicle id="veh963" depart="2889.00">
        <route edges="right1C1 C1B1 B1B2 B2top1"/>
    </vehicle>
    <vehicle id="veh964" depart="2892.00">
        <route edges="right2C2 C2B2 B2top1"/>
    </vehicle>
    <vehicle id="veh965" depart="2895.00">
        <route edges="right1C1 C1C2 C2top2"/>
    </vehicle>
    <vehicle id="veh966" depart="2898.00">
        <route edges="top0A2 A2left2"/>
    </vehicle>
    <vehicle id="veh967" depart="2901.00">
        <route edges="bottom0A0 A0A1 A1B1 B1C1 C1C2 C2top2"/>
    </vehicle>
    <vehicle id="veh968" depart="2904.00">
        <route edges="left1A1 A1B1 B1C1 C1right1"/>
    </vehicle>
    <vehicle id="veh969" depart="2907.00">
        <route edges="bottom2C0 C0B0 B0bottom1"/>
    </vehicle>
    <vehicle id="veh970" depart="2910.00">
        <route edges="left1A1 A1B1 B1C1 C1C0 C0right0"/>
    </vehicle>
    <vehicle id="veh971" depart="2913.00">
        <route edges="top2C2 C2B2 B2top1"/>
    </vehicle>
    <vehicle id="veh972" depart="2916.00">
        <route edges="right0C0 C0B0 B0A0 A0A1 A1A2 A2top0"/>
    </vehicle>
    <vehicle id="veh973" depart="2919.00">
        <route edges="bottom2C0 C0C1 C1C2 C2top2"/>
    </vehicle>
    <vehicle id="veh974" depart="2922.00">
        <route edges="bottom1B0 B0B1 B1B2 B2C2 C2top2"/>
    </vehicle>
    <vehicle id="veh975" depart="2925.00">
        <route edges="right1C1 C1B1 B1A1 A1A0 A0bottom0"/>
    </vehicle>
    <vehicle id="veh976" depart="2928.00">
        <route edges="top1B2 B2B1 B1B0 B0A0 A0left0"/>
    </vehicle>
    <vehicle id="veh977" depart="2931.00">
        <route edges="right0C0 C0B0 B0A0 A0left0"/>
    </vehicle>
    <vehicle id="veh978" depart="2934.00">
        <route edges="top2C2 C2B2 B2A2 A2left2"/>
    </vehicle>
    <vehicle id="veh979" depart="2937.00">
        <route edges="top1B2 B2B1 B1B0 B0A0 A0bottom0"/>
    </vehicle>
    <vehicle id="veh980" depart="2940.00">
        <route edges="right1C1 C1B1 B1A1 A1A0 A0bottom0"/>
    </vehicle>
    <vehicle id="veh981" depart="2943.00">
        <route edges="bottom0A0 A0A1 A1A2 A2B2 B2top1"/>
    </vehicle>
    <vehicle id="veh982" depart="2946.00">
        <route edges="top2C2 C2C1 C1C0 C0right0"/>
    </vehicle>
    <vehicle id="veh983" depart="2949.00">
        <route edges="top1B2 B2B1 B1C1 C1right1"/>
    </vehicle>
    <vehicle id="veh984" depart="2952.00">
        <route edges="right0C0 C0B0 B0A0 A0bottom0"/>
    </vehicle>
    <vehicle id="veh985" depart="2955.00">
        <route edges="right0C0 C0B0 B0A0 A0A1 A1left1"/>
    </vehicle>
    <vehicle id="veh986" depart="2958.00">
        <route edges="right0C0 C0B0 B0A0 A0A1 A1A2 A2top0"/>
    </vehicle>
    <vehicle id="veh987" depart="2961.00">
        <route edges="left2A2 A2A1 A1left1"/>
    </vehicle>
    <vehicle id="veh988" depart="2964.00">
        <route edges="right2C2 C2B2 B2B1 B1B0 B0bottom1"/>
    </vehicle>
    <vehicle id="veh989" depart="2967.00">
        <route edges="left2A2 A2A1 A1A0 A0bottom0"/>
    </vehicle>
    <vehicle id="veh990" depart="2970.00">
        <route edges="left2A2 A2B2 B2top1"/>
    </vehicle>
    <vehicle id="veh991" depart="2973.00">
        <route edges="top2C2 C2B2 B2top1"/>
    </vehicle>
    <vehicle id="veh992" depart="2976.00">
        <route edges="bottom1B0 B0B1 B1B2 B2A2 A2left2"/>
    </vehicle>
    <vehicle id="veh993" depart="2979.00">
        <route edges="left1A1 A1B1 B1C1 C1C0 C0right0"/>
    </vehicle>
    <vehicle id="veh994" depart="2982.00">
        <route edges="top1B2 B2C2 C2top2"/>
    </vehicle>
    <vehicle id="veh995" depart="2985.00">
        <route edges="bottom0A0 A0B0 B0bottom1"/>
    </vehicle>
    <vehicle id="veh996" depart="2988.00">
        <route edges="right1C1 C1C0 C0right0"/>
    </vehicle>
    <vehicle id="veh997" depart="2991.00">
        <route edges="right1C1 C1C0 C0bottom2"/>
    </vehicle>
    <vehicle id="veh998" depart="2994.00">
        <route edges="top2C2 C2C1 C1C0 C0B0 B0A0 A0left0"/>
    </vehicle>
    <vehicle id="veh999" depart="2997.00">
        <route edges="right0C0 C0C1 C1C2 C2top2"/>
    </vehicle>
    <vehicle id="veh1000" depart="3000.00">
        <route edges="bottom0A0 A0left0"/>
    </vehicle>
    <vehicle id="veh1001" depart="3003.00">
        <route edges="top1B2 B2C2 C2top2"/>
    </vehicle>
    <vehicle id="veh1002" depart="3006.00">
        <route edges="top0A2 A2A1 A1A0 A0B0 B0C0 C0right0"/>
    </vehicle>
    <vehicle id="veh1003" depart="3009.00">
        <route edges="right0C0 C0B0 B0B1 B1B2 B2top1"/>
    </vehicle>
    <vehicle id="veh1004" depart="3012.00">
        <route edges="top0A2 A2A1 A1B1 B1C1 C1right1"/>
    </vehicle>
    <vehicle id="veh1005" depart="3015.00">
        <route edges="B0B1 B1A1 A1A0 A0bottom0"/>
    </vehicle>
    <vehicle id="veh1006" depart="3018.00">
        <route edges="top0A2 A2B2 B2C2 C2top2"/>
    </vehicle>
    <vehicle id="veh1007" depart="3021.00">
        <route edges="left1A1 A1A2 A2top0"/>
    </vehicle>
    <vehicle id="veh1008" depart="3024.00">
        <route edges="bottom0A0 A0A1 A1B1 B1C1 C1right1"/>
    </vehicle>
    <vehicle id="veh1009" depart="3027.00">
        <route edges="left0A0 A0B0 B0C0 C0bottom2"/>
    </vehicle>
    <vehicle id="veh1010" depart="3030.00">
        <route edges="right0C0 C0B0 B0A0 A0A1 A1A2 A2top0"/>
    </vehicle>
    <vehicle id="veh1011" depart="3033.00">
        <route edges="right2C2 C2B2 B2B1 B1B0 B0bottom1"/>
    </vehicle>
    <vehicle id="veh1012" depart="3036.00">
        <route edges="bottom2C0 C0C1 C1C2 C2right2"/>
    </vehicle>
    <vehicle id="veh1013" depart="3039.00">
        <route edges="bottom2C0 C0B0 B0A0 A0left0"/>
    </vehicle>
    <vehicle id="veh1014" depart="3042.00">
        <route edges="left0A0 A0B0 B0bottom1"/>
    </vehicle>
    <vehicle id="veh1015" depart="3045.00">
        <route edges="top0A2 A2left2"/>
    </vehicle>
    <vehicle id="veh1016" depart="3048.00">
        <route edges="left0A0 A0B0 B0B1 B1B2 B2top1"/>
    </vehicle>
    <vehicle id="veh1017" depart="3051.00">
        <route edges="left0A0 A0A1 A1A2 A2B2 B2C2 C2right2"/>
    </vehicle>
    <vehicle id="veh1018" depart="3054.00">
        <route edges="bottom2C0 C0C1 C1B1 B1A1 A1left1"/>
    </vehicle>
    <vehicle id="veh1019" depart="3057.00">
        <route edges="left0A0 A0A1 A1A2 A2left2"/>
    </vehicle>
    <vehicle id="veh1020" depart="3060.00">
        <route edges="right2C2 C2C1 C1C0 C0right0"/>
    </vehicle>
    <vehicle id="veh1021" depart="3063.00">
        <route edges="top0A2 A2B2 B2top1"/>
    </vehicle>
    <vehicle id="veh1022" depart="3066.00">
        <route edges="bottom0A0 A0A1 A1B1 B1C1 C1right1"/>
    </vehicle>
    <vehicle id="veh1023" depart="3069.00">
        <route edges="bottom2C0 C0C1 C1B1 B1A1 A1left1"/>
    </vehicle>
    <vehicle id="veh1024" depart="3072.00">
        <route edges="left1A1 A1B1 B1C1 C1C2 C2top2"/>
    </vehicle>
    <vehicle id="veh1025" depart="3075.00">
        <route edges="left1A1 A1A2 A2top0"/>
    </vehicle>
    <vehicle id="veh1026" depart="3078.00">
        <route edges="top1B2 B2C2 C2top2"/>
    </vehicle>
    <vehicle id="veh1027" depart="3081.00">
        <route edges="left1A1 A1A0 A0left0"/>
    </vehicle>
    <vehicle id="veh1028" depart="3084.00">
        <route edges="top0A2 A2A1 A1B1 B1C1 C1right1"/>
    </vehicle>
    <vehicle id="veh1029" depart="3087.00">
        <route edges="left1A1 A1B1 B1C1 C1right1"/>
    </vehicle>
    <vehicle id="veh1030" depart="3090.00">
        <route edges="left1A1 A1A2 A2left2"/>
    </vehicle>
    <vehicle id="veh1031" depart="3093.00">
        <route edges="right1C1 C1C0 C0right0"/>
    </vehicle>
    <vehicle id="veh1032" depart="3096.00">
        <route edges="left2A2 A2B2 B2C2 C2C1 C1right1"/>
    </vehicle>
    <vehicle id="veh1033" depart="3099.00">
        <route edges="bottom0A0 A0B0 B0bottom1"/>
    </vehicle>
    <vehicle id="veh1034" depart="3102.00">
        <route edges="left1A1 A1A0 A0bottom0"/>
    </vehicle>
    <vehicle id="veh1035" depart="3105.00">
        <route edges="top1B2 B2B1 B1B0 B0A0 A0left0"/>
    </vehicle>
    <vehicle id="veh1036" depart="3108.00">
        <route edges="bottom2C0 C0C1 C1C2 C2right2"/>
    </vehicle>
    <vehicle id="veh1037" depart="3111.00">
        <route edges="left1A1 A1B1 B1C1 C1C2 C2top2"/>
    </vehicle>
    <vehicle id="veh1038" depart="3114.00">
        <route edges="bottom1B0 B0C0 C0right0"/>
    </vehicle>
    <vehicle id="veh1039" depart="3117.00">
        <route edges="top2C2 C2C1 C1B1 B1A1 A1left1"/>
    </vehicle>
    <vehicle id="veh1040" depart="3120.00">
        <route edges="bottom1B0 B0C0 C0right0"/>
    </vehicle>
    <vehicle id="veh1041" depart="3123.00">
        <route edges="top1B2 B2B1 B1B0 B0C0 C0right0"/>
    </vehicle>
    <vehicle id="veh1042" depart="3126.00">
        <route edges="top2C2 C2C1 C1C0 C0B0 B0bottom1"/>
    </vehicle>
    <vehicle id="veh1043" depart="3129.00">
        <route edges="left1A1 A1A0 A0left0"/>
    </vehicle>
    <vehicle id="veh1044" depart="3132.00">
        <route edges="left0A0 A0B0 B0C0 C0C1 C1C2 C2top2"/>
    </vehicle>
    <vehicle id="veh1045" depart="3135.00">
        <route edges="bottom0A0 A0A1 A1left1"/>
    </vehicle>
    <vehicle id="veh1046" depart="3138.00">
        <route edges="left1A1 A1A0 A0bottom0"/>
    </vehicle>
    <vehicle id="veh1047" depart="3141.00">
        <route edges="left0A0 A0A1 A1left1"/>
    </vehicle>
    <vehicle id="veh1048" depart="3144.00">
        <route edges="bottom1B0 B0B1 B1B2 B2top1"/>
    </vehicle>
    <vehicle id="veh1049" depart="3147.00">
        <route edges="right0C0 C0B0 B0B1 B1B2 B2top1"/>
    </vehicle>
    <vehicle id="veh1050" depart="3150.00">
        <route edges="top0A2 A2B2 B2top1"/>
    </vehicle>
    <vehicle id="veh1051" depart="3153.00">
        <route edges="top2C2 C2C1 C1B1 B1A1 A1A0 A0bottom0"/>
    </vehicle>
    <vehicle id="veh1052" depart="3156.00">
        <route edges="bottom2C0 C0B0 B0A0 A0bottom0"/>
    </vehicle>
    <vehicle id="veh1053" depart="3159.00">
        <route edges="left0A0 A0B0 B0C0 C0C1 C1right1"/>
    </vehicle>
    <vehicle id="veh1054" depart="3162.00">
        <route edges="top2C2 C2B2 B2top1"/>
    </vehicle>
    <vehicle id="veh1055" depart="3165.00">
        <route edges="bottom1B0 B0B1 B1B2 B2A2 A2left2"/>
    </vehicle>
    <vehicle id="veh1056" depart="3168.00">
        <route edges="right0C0 C0B0 B0B1 B1B2 B2A2 A2left2"/>
    </vehicle>
    <vehicle id="veh1057" depart="3171.00">
        <route edges="top0A2 A2B2 B2C2 C2top2"/>
    </vehicle>
    <vehicle id="veh1058" depart="3174.00">
        <route edges="left2A2 A2B2 B2C2 C2C1 C1C0 C0bottom2"/>
    </vehicle>
    <vehicle id="veh1059" depart="3177.00">
        <route edges="top1B2 B2B1 B1B0 B0bottom1"/>
    </vehicle>
    <vehicle id="veh1060" depart="3180.00">
        <route edges="bottom2C0 C0C1 C1C2 C2top2"/>
    </vehicle>
    <vehicle id="veh1061" depart="3183.00">
        <route edges="top2C2 C2C1 C1B1 B1A1 A1A0 A0bottom0"/>
    </vehicle>
    <vehicle id="veh1062" depart="3186.00">
        <route edges="bottom0A0 A0left0"/>
    </vehicle>
    <vehicle id="veh1063" depart="3189.00">
        <route edges="bottom2C0 C0right0"/>
    </vehicle>
    <vehicle id="veh1064" depart="3192.00">
        <route edges="bottom2C0 C0B0 B0A0 A0bottom0"/>
    </vehicle>
    <vehicle id="veh1065" depart="3195.00">
        <route edges="bottom2C0 C0C1 C1right1"/>
    </vehicle>
    <vehicle id="veh1066" depart="3198.00">
        <route edges="left2A2 A2B2 B2C2 C2C1 C1C0 C0bottom2"/>
    </vehicle>
    <vehicle id="veh1067" depart="3201.00">
        <route edges="left2A2 A2A1 A1left1"/>
    </vehicle>
    <vehicle id="veh1068" depart="3204.00">
        <route edges="bottom0A0 A0A1 A1A2 A2left2"/>
    </vehicle>
    <vehicle id="veh1069" depart="3207.00">
        <route edges="bottom0A0 A0A1 A1A2 A2left2"/>
    </vehicle>
    <vehicle id="veh1070" depart="3210.00">
        <route edges="right1C1 C1B1 B1A1 A1A2 A2top0"/>
    </vehicle>
    <vehicle id="veh1071" depart="3213.00">
        <route edges="left2A2 A2B2 B2C2 C2C1 C1C0 C0bottom2"/>
    </vehicle>
    <vehicle id="veh1072" depart="3216.00">
        <route edges="left0A0 A0A1 A1A2 A2top0"/>
    </vehicle>
    <vehicle id="veh1073" depart="3219.00">
        <route edges="left1A1 A1B1 B1B2 B2top1"/>
    </vehicle>
    <vehicle id="veh1074" depart="3222.00">
        <route edges="top1B2 B2B1 B1A1 A1left1"/>
    </vehicle>
    <vehicle id="veh1075" depart="3225.00">
        <route edges="top2C2 C2right2"/>
    </vehicle>
    <vehicle id="veh1076" depart="3228.00">
        <route edges="top1B2 B2B1 B1B0 B0A0 A0left0"/>
    </vehicle>
    <vehicle id="veh1077" depart="3231.00">
        <route edges="right0C0 C0C1 C1C2 C2top2"/>
    </vehicle>
    <vehicle id="veh1078" depart="3234.00">
        <route edges="left0A0 A0A1 A1left1"/>
    </vehicle>
    <vehicle id="veh1079" depart="3237.00">
        <route edges="right2C2 C2B2 B2A2 A2A1 A1left1"/>
    </vehicle>
    <vehicle id="veh1080" depart="3240.00">
        <route edges="right0C0 C0B0 B0A0 A0left0"/>
    </vehicle>
    <vehicle id="veh1081" depart="3243.00">
        <route edges="top2C2 C2B2 B2A2 A2left2"/>
    </vehicle>
    <vehicle id="veh1082" depart="3246.00">
        <route edges="bottom1B0 B0C0 C0right0"/>
    </vehicle>
    <vehicle id="veh1083" depart="3249.00">
        <route edges="left1A1 A1B1 B1B2 B2top1"/>
    </vehicle>
    <vehicle id="veh1084" depart="3252.00">
        <route edges="left2A2 A2B2 B2C2 C2top2"/>
    </vehicle>
    <vehicle id="veh1085" depart="3255.00">
        <route edges="right0C0 C0B0 B0A0 A0A1 A1A2 A2top0"/>
    </vehicle>
    <vehicle id="veh1086" depart="3258.00">
        <route edges="C1B1 B1B0 B0bottom1"/>
    </vehicle>
    <vehicle id="veh1087" depart="3261.00">
        <route edges="left0A0 A0B0 B0B1 B1B2 B2top1"/>
    </vehicle>
    <vehicle id="veh1088" depart="3264.00">
        <route edges="right1C1 C1B1 B1B0 B0bottom1"/>
    </vehicle>
    <vehicle id="veh1089" depart="3267.00">
        <route edges="left2A2 A2B2 B2C2 C2C1 C1C0 C0bottom2"/>
    </vehicle>
    <vehicle id="veh1090" depart="3270.00">
        <route edges="top2C2 C2B2 B2A2 A2left2"/>
    </vehicle>
    <vehicle id="veh1091" depart="3273.00">
        <route edges="left2A2 A2A1 A1A0 A0left0"/>
    </vehicle>
    <vehicle id="veh1092" depart="3276.00">
        <route edges="top0A2 A2A1 A1left1"/>
    </vehicle>
    <vehicle id="veh1093" depart="3279.00">
        <route edges="top0A2 A2A1 A1B1 B1C1 C1right1"/>
    </vehicle>
    <vehicle id="veh1094" depart="3282.00">
        <route edges="left0A0 A0A1 A1A2 A2B2 B2C2 C2right2"/>
    </vehicle>
    <vehicle id="veh1095" depart="3285.00">
        <route edges="right0C0 C0B0 B0bottom1"/>
    </vehicle>
    <vehicle id="veh1096" depart="3288.00">
        <route edges="right0C0 C0C1 C1C2 C2top2"/>
    </vehicle>
    <vehicle id="veh1097" depart="3291.00">
        <route edges="left2A2 A2B2 B2B1 B1B0 B0bottom1"/>
    </vehicle>
    <vehicle id="veh1098" depart="3294.00">
        <route edges="left0A0 A0A1 A1A2 A2B2 B2C2 C2right2"/>
    </vehicle>
    <vehicle id="veh1099" depart="3297.00">
        <route edges="right0C0 C0B0 B0A0 A0A1 A1A2 A2top0"/>
    </vehicle>
    <vehicle id="veh1100" depart="3300.00">
        <route edges="bottom2C0 C0C1 C1B1 B1A1 A1left1"/>
    </vehicle>
    <vehicle id="veh1101" depart="3303.00">
        <route edges="top1B2 B2B1 B1C1 C1right1"/>
    </vehicle>
    <vehicle id="veh1102" depart="3306.00">
        <route edges="right2C2 C2C1 C1right1"/>
    </vehicle>
    <vehicle id="veh1103" depart="3309.00">
        <route edges="right2C2 C2C1 C1right1"/>
    </vehicle>
    <vehicle id="veh1104" depart="3312.00">
        <route edges="top0A2 A2A1 A1left1"/>
    </vehicle>
    <vehicle id="veh1105" depart="3315.00">
        <route edges="top0A2 A2left2"/>
    </vehicle>
    <vehicle id="veh1106" depart="3318.00">
        <route edges="bottom2C0 C0C1 C1C2 C2top2"/>
    </vehicle>
    <vehicle id="veh1107" depart="3321.00">
        <route edges="bottom0A0 A0A1 A1A2 A2B2 B2top1"/>
    </vehicle>
    <vehicle id="veh1108" depart="3324.00">
        <route edges="left1A1 A1B1 B1C1 C1right1"/>
    </vehicle>
    <vehicle id="veh1109" depart="3327.00">
        <route edges="right1C1 C1C2 C2right2"/>
    </vehicle>
    <vehicle id="veh1110" depart="3330.00">
        <route edges="top2C2 C2C1 C1C0 C0bottom2"/>
    </vehicle>
    <vehicle id="veh1111" depart="3333.00">
        <route edges="bottom0A0 A0B0 B0C0 C0right0"/>
    </vehicle>
    <vehicle id="veh1112" depart="3336.00">
        <route edges="bottom1B0 B0B1 B1B2 B2C2 C2top2"/>
    </vehicle>
    <vehicle id="veh1113" depart="3339.00">
        <route edges="top1B2 B2A2 A2left2"/>
    </vehicle>
    <vehicle id="veh1114" depart="3342.00">
        <route edges="bottom2C0 C0right0"/>
    </vehicle>
    <vehicle id="veh1115" depart="3345.00">
        <route edges="top0A2 A2B2 B2C2 C2top2"/>
    </vehicle>
    <vehicle id="veh1116" depart="3348.00">
        <route edges="right1C1 C1B1 B1A1 A1A0 A0left0"/>
    </vehicle>
    <vehicle id="veh1117" depart="3351.00">
        <route edges="right2C2 C2B2 B2A2 A2A1 A1A0 A0bottom0"/>
    </vehicle>
    <vehicle id="veh1118" depart="3354.00">
        <route edges="top1B2 B2B1 B1C1 C1right1"/>
    </vehicle>
    <vehicle id="veh1119" depart="3357.00">
        <route edges="top0A2 A2B2 B2C2 C2right2"/>
    </vehicle>
    <vehicle id="veh1120" depart="3360.00">
        <route edges="right0C0 C0C1 C1C2 C2top2"/>
    </vehicle>
    <vehicle id="veh1121" depart="3363.00">
        <route edges="right1C1 C1B1 B1B0 B0bottom1"/>
    </vehicle>
    <vehicle id="veh1122" depart="3366.00">
        <route edges="left1A1 A1A2 A2top0"/>
    </vehicle>
    <vehicle id="veh1123" depart="3369.00">
        <route edges="bottom0A0 A0left0"/>
    </vehicle>
    <vehicle id="veh1124" depart="3372.00">
        <route edges="top0A2 A2A1 A1left1"/>
    </vehicle>
    <vehicle id="veh1125" depart="3375.00">
        <route edges="right2C2 C2B2 B2top1"/>
    </vehicle>
    <vehicle id="veh1126" depart="3378.00">
        <route edges="left0A0 A0A1 A1A2 A2left2"/>
    </vehicle>
    <vehicle id="veh1127" depart="3381.00">
        <route edges="right2C2 C2top2"/>
    </vehicle>
    <vehicle id="veh1128" depart="3384.00">
        <route edges="left0A0 A0B0 B0C0 C0C1 C1C2 C2top2"/>
    </vehicle>
    <vehicle id="veh1129" depart="3387.00">
        <route edges="top1B2 B2A2 A2left2"/>
    </vehicle>
    <vehicle id="veh1130" depart="3390.00">
        <route edges="top2C2 C2C1 C1C0 C0bottom2"/>
    </vehicle>
    <vehicle id="veh1131" depart="3393.00">
        <route edges="top2C2 C2C1 C1right1"/>
    </vehicle>
    <vehicle id="veh1132" depart="3396.00">
        <route edges="left0A0 A0A1 A1A2 A2left2"/>
    </vehicle>
    <vehicle id="veh1133" depart="3399.00">
        <route edges="right0C0 C0B0 B0bottom1"/>
    </vehicle>
    <vehicle id="veh1134" depart="3402.00">
        <route edges="bottom0A0 A0A1 A1A2 A2B2 B2C2 C2right2"/>
    </vehicle>
    <vehicle id="veh1135" depart="3405.00">
        <route edges="right0C0 C0B0 B0bottom1"/>
    </vehicle>
    <vehicle id="veh1136" depart="3408.00">
        <route edges="right2C2 C2B2 B2A2 A2A1 A1left1"/>
    </vehicle>
    <vehicle id="veh1137" depart="3411.00">
        <route edges="bottom2C0 C0C1 C1C2 C2B2 B2top1"/>
    </vehicle>
    <vehicle id="veh1138" depart="3414.00">
        <route edges="bottom2C0 C0C1 C1C2 C2B2 B2A2 A2left2"/>
    </vehicle>
    <vehicle id="veh1139" depart="3417.00">
        <route edges="left1A1 A1B1 B1B2 B2top1"/>
    </vehicle>
    <vehicle id="veh1140" depart="3420.00">
        <route edges="top2C2 C2C1 C1C0 C0bottom2"/>
    </vehicle>
    <vehicle id="veh1141" depart="3423.00">
        <route edges="left1A1 A1A2 A2top0"/>
    </vehicle>
    <vehicle id="veh1142" depart="3426.00">
        <route edges="bottom2C0 C0B0 B0bottom1"/>
    </vehicle>
    <vehicle id="veh1143" depart="3429.00">
        <route edges="top2C2 C2C1 C1C0 C0B0 B0A0 A0left0"/>
    </vehicle>
    <vehicle id="veh1144" depart="3432.00">
        <route edges="left2A2 A2B2 B2B1 B1B0 B0C0 C0right0"/>
    </vehicle>
    <vehicle id="veh1145" depart="3435.00">
        <route edges="top0A2 A2B2 B2top1"/>
    </vehicle>
    <vehicle id="veh1146" depart="3438.00">
        <route edges="right1C1 C1C2 C2top2"/>
    </vehicle>
    <vehicle id="veh1147" depart="3441.00">
        <route edges="top1B2 B2A2 A2left2"/>
    </vehicle>
    <vehicle id="veh1148" depart="3444.00">
        <route edges="right0C0 C0C1 C1C2 C2top2"/>
    </vehicle>
    <vehicle id="veh1149" depart="3447.00">
        <route edges="right0C0 C0B0 B0A0 A0A1 A1left1"/>
    </vehicle>
    <vehicle id="veh1150" depart="3450.00">
        <route edges="top0A2 A2A1 A1A0 A0bottom0"/>
    </vehicle>
    <vehicle id="veh1151" depart="3453.00">
        <route edges="bottom1B0 B0B1 B1B2 B2top1"/>
    </vehicle>
    <vehicle id="veh1152" depart="3456.00">
        <route edges="left0A0 A0B0 B0C0 C0right0"/>
    </vehicle>
    <vehicle id="veh1153" depart="3459.00">
        <route edges="right2C2 C2B2 B2A2 A2left2"/>
    </vehicle>
    <vehicle id="veh1154" depart="3462.00">
        <route edges="top0A2 A2B2 B2C2 C2C1 C1C0 C0bottom2"/>
    </vehicle>
    <vehicle id="veh1155" depart="3465.00">
        <route edges="right2C2 C2B2 B2B1 B1B0 B0bottom1"/>
    </vehicle>
    <vehicle id="veh1156" depart="3468.00">
        <route edges="left2A2 A2A1 A1A0 A0left0"/>
    </vehicle>
    <vehicle id="veh1157" depart="3471.00">
        <route edges="left2A2 A2B2 B2C2 C2top2"/>
    </vehicle>
    <vehicle id="veh1158" depart="3474.00">
        <route edges="top1B2 B2B1 B1B0 B0A0 A0bottom0"/>
    </vehicle>
    <vehicle id="veh1159" depart="3477.00">
        <route edges="bottom0A0 A0A1 A1A2 A2left2"/>
    </vehicle>
    <vehicle id="veh1160" depart="3480.00">
        <route edges="right2C2 C2B2 B2B1 B1B0 B0bottom1"/>
    </vehicle>
    <vehicle id="veh1161" depart="3483.00">
        <route edges="left1A1 A1B1 B1C1 C1C0 C0bottom2"/>
    </vehicle>
    <vehicle id="veh1162" depart="3486.00">
        <route edges="right2C2 C2C1 C1C0 C0bottom2"/>
    </vehicle>
    <vehicle id="veh1163" depart="3489.00">
        <route edges="bottom0A0 A0B0 B0C0 C0right0"/>
    </vehicle>
    <vehicle id="veh1164" depart="3492.00">
        <route edges="bottom1B0 B0A0 A0bottom0"/>
    </vehicle>
    <vehicle id="veh1165" depart="3495.00">
        <route edges="left2A2 A2A1 A1A0 A0bottom0"/>
    </vehicle>
    <vehicle id="veh1166" depart="3498.00">
        <route edges="bottom0A0 A0A1 A1A2 A2top0"/>
    </vehicle>
    <vehicle id="veh1167" depart="3501.00">
        <route edges="left2A2 A2A1 A1A0 A0left0"/>
    </vehicle>
    <vehicle id="veh1168" depart="3504.00">
        <route edges="top2C2 C2right2"/>
    </vehicle>
    <vehicle id="veh1169" depart="3507.00">
        <route edges="left2A2 A2B2 B2C2 C2C1 C1C0 C0bottom2"/>
    </vehicle>
    <vehicle id="veh1170" depart="3510.00">
        <route edges="left0A0 A0B0 B0C0 C0C1 C1C2 C2top2"/>
    </vehicle>
    <vehicle id="veh1171" depart="3513.00">
        <route edges="bottom1B0 B0B1 B1B2 B2A2 A2left2"/>
    </vehicle>
    <vehicle id="veh1172" depart="3516.00">
        <route edges="bottom2C0 C0C1 C1C2 C2right2"/>
    </vehicle>
    <vehicle id="veh1173" depart="3519.00">
        <route edges="right0C0 C0B0 B0A0 A0A1 A1A2 A2top0"/>
    </vehicle>
    <vehicle id="veh1174" depart="3522.00">
        <route edges="left1A1 A1B1 B1C1 C1C2 C2right2"/>
    </vehicle>
    <vehicle id="veh1175" depart="3525.00">
        <route edges="left0A0 A0B0 B0C0 C0C1 C1right1"/>
    </vehicle>
    <vehicle id="veh1176" depart="3528.00">
        <route edges="right2C2 C2B2 B2B1 B1B0 B0bottom1"/>
    </vehicle>
    <vehicle id="veh1177" depart="3531.00">
        <route edges="left1A1 A1B1 B1B0 B0bottom1"/>
    </vehicle>
    <vehicle id="veh1178" depart="3534.00">
        <route edges="right1C1 C1B1 B1A1 A1A2 A2top0"/>
    </vehicle>
    <vehicle id="veh1179" depart="3537.00">
        <route edges="left0A0 A0B0 B0C0 C0C1 C1right1"/>
    </vehicle>
    <vehicle id="veh1180" depart="3540.00">
        <route edges="left2A2 A2B2 B2B1 B1B0 B0bottom1"/>
    </vehicle>
    <vehicle id="veh1181" depart="3543.00">
        <route edges="top1B2 B2B1 B1B0 B0bottom1"/>
    </vehicle>
    <vehicle id="veh1182" depart="3546.00">
        <route edges="left1A1 A1B1 B1C1 C1C2 C2right2"/>
    </vehicle>
    <vehicle id="veh1183" depart="3549.00">
        <route edges="top2C2 C2C1 C1right1"/>
    </vehicle>
    <vehicle id="veh1184" depart="3552.00">
        <route edges="left1A1 A1B1 B1C1 C1C0 C0right0"/>
    </vehicle>
    <vehicle id="veh1185" depart="3555.00">
        <route edges="right2C2 C2B2 B2A2 A2left2"/>
    </vehicle>
    <vehicle id="veh1186" depart="3558.00">
        <route edges="right2C2 C2top2"/>
    </vehicle>
    <vehicle id="veh1187" depart="3561.00">
        <route edges="right1C1 C1C0 C0right0"/>
    </vehicle>
    <vehicle id="veh1188" depart="3564.00">
        <route edges="left2A2 A2B2 B2C2 C2C1 C1C0 C0bottom2"/>
    </vehicle>
    <vehicle id="veh1189" depart="3567.00">
        <route edges="bottom2C0 C0C1 C1right1"/>
    </vehicle>
    <vehicle id="veh1190" depart="3570.00">
        <route edges="right0C0 C0C1 C1C2 C2top2"/>
    </vehicle>
    <vehicle id="veh1191" depart="3573.00">
        <route edges="left1A1 A1B1 B1C1 C1C0 C0right0"/>
    </vehicle>
    <vehicle id="veh1192" depart="3576.00">
        <route edges="bottom0A0 A0A1 A1A2 A2top0"/>
    </vehicle>
    <vehicle id="veh1193" depart="3579.00">
        <route edges="top0A2 A2left2"/>
    </vehicle>
    <vehicle id="veh1194" depart="3582.00">
        <route edges="right1C1 C1B1 B1A1 A1left1"/>
    </vehicle>
    <vehicle id="veh1195" depart="3585.00">
        <route edges="left1A1 A1B1 B1C1 C1C2 C2top2"/>
    </vehicle>
    <vehicle id="veh1196" depart="3588.00">
        <route edges="bottom2C0 C0C1 C1C2 C2right2"/>
    </vehicle>
    <vehicle id="veh1197" depart="3591.00">
        <route edges="bottom0A0 A0A1 A1A2 A2B2 B2top1"/>
    </vehicle>
    <vehicle id="veh1198" depart="3594.00">
        <route edges="top0A2 A2B2 B2C2 C2right2"/>
    </vehicle>
    <vehicle id="veh1199" depart="3597.00">
        <route edges="left1A1 A1B1 B1C1 C1C0 C0bottom2"/>
    </vehicle>
</routes>
