<?xml version="1.0" encoding="UTF-8"?>

<!-- generated on 2026-12-13 08:06:47.115517 by Eclipse SUMO randomTrips.py v1.28.0
<configuration>
    <net-file value="/tmp/tmpvebjam5l/grid.net.xml"/>
    <output-trip-file value="/tmp/tmpvebjam5l/trips.rou.xml"/>
    <fringe-factor value="max"/>
    <seed value="1"/>
    <min-distance value="100.0"/>
    <end value="2300.0"/>
    <period value="1.666667"/>
</configuration>
-->

<!-- generated on 2026-12-13T08:06:47.064452+00:00 by Eclipse SUMO duarouter 1.28.0
<duarouterConfiguration xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/duarouterConfiguration.xsd">

    <input>
        <net-file value="/tmp/tmpvebjam5l/grid.net.xml"/>
        <route-files value="/tmp/tmpvebjam5l/trips.rou.xml"/>
    </input>

    <output>
        <output-file value="routes.rou.xml"/>
        <alternatives-output value="NUL"/>
    </output>

    <report>
        <no-warnings value="true"/>
        <ignore-errors value="true"/>
        <no-step-log value="true"/>
    </report>

</duarouterConfiguration>
-->

<routes xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/routes_file.xsd">
    <vehicle id="0" depart="0.00">
        <route edges="bottom1B0 B0B1 B1right1"/>
    </vehicle>
    <vehicle id="1" depart="1.67">
        <route edges="top0A1 A1left1"/>
    </vehicle>
    <vehicle id="2" depart="3.33">
        <route edges="left1A1 A1top0"/>
    </vehicle>
    <vehicle id="3" depart="5.00">
        <route edges="top0A1 A1A0 A0bottom0"/>
    </vehicle>
    <vehicle id="4" depart="6.67">
        <route edges="left1A1 A1B1 B1B0 B0right0"/>
    </vehicle>
    <vehicle id="5" depart="8.33">
        <route edges="bottom1B0 B0B1 B1top1"/>
    </vehicle>
    <vehicle id="6" depart="10.00">
        <route edges="top1B1 B1B0 B0A0 A0bottom0"/>
    </vehicle>
    <vehicle id="7" depart="11.67">
        <route edges="bottom0A0 A0B0 B0bottom1"/>
    </vehicle>
    <vehicle id="8" depart="13.33">
        <route edges="top1B1 B1A1 A1top0"/>
    </vehicle>
    <vehicle id="9" depart="15.00">
        <route edges="bottom1B0 B0A0 A0A1 A1top0"/>
    </vehicle>
    <vehicle id="10" depart="16.67">
        <route edges="bottom0A0 A0left0"/>
    </vehicle>
    <vehicle id="11" depart="18.33">
        <route edges="left1A1 A1top0"/>
    </vehicle>
    <vehicle id="12" depart="20.00">
        <route edges="bottom1B0 B0A0 A0left0"/>
    </vehicle>
    <vehicle id="13" depart="21.67">
        <route edges="bottom1B0 B0A0 A0A1 A1top0"/>
    </vehicle>
    <vehicle id="14" depart="23.33">
        <route edges="left0A0 A0bottom0"/>
    </vehicle>
    <vehicle id="15" depart="25.00">
        <route edges="top0A1 A1B1 B1B0 B0bottom1"/>
    </vehicle>
    <vehicle id="16" depart="26.67">
        <route edges="right1B1 B1B0 B0A0 A0left0"/>
    </vehicle>
    <vehicle id="17" depart="28.33">
        <route edges="top1B1 B1right1"/>
    </vehicle>
    <vehicle id="18" depart="30.00">
        <route edges="bottom0A0 A0A1 A1left1"/>
    </vehicle>
    <vehicle id="19" depart="31.67">
        <route edges="right1B1 B1B0 B0right0"/>
    </vehicle>
    <vehicle id="20" depart="33.33">
        <route edges="top1B1 B1A1 A1top0"/>
    </vehicle>
    <vehicle id="21" depart="35.00">
        <route edges="top0A1 A1A0 A0B0 B0right0"/>
    </vehicle>
    <vehicle id="22" depart="36.67">
        <route edges="left0A0 A0B0 B0bottom1"/>
    </vehicle>
    <vehicle id="23" depart="38.33">
        <route edges="top1B1 B1right1"/>
    </vehicle>
    <vehicle id="24" depart="40.00">
        <route edges="right0B0 B0bottom1"/>
    </vehicle>
    <vehicle id="25" depart="41.67">
        <route edges="bottom0A0 A0left0"/>
    </vehicle>
    <vehicle id="26" depart="43.33">
        <route edges="right1B1 B1B0 B0right0"/>
    </vehicle>
    <vehicle id="27" depart="45.00">
        <route edges="left0A0 A0A1 A1top0"/>
    </vehicle>
    <vehicle id="28" depart="46.67">
        <route edges="right0B0 B0B1 B1right1"/>
    </vehicle>
    <vehicle id="29" depart="48.33">
        <route edges="right0B0 B0A0 A0A1 A1top0"/>
    </vehicle>
    <vehicle id="30" depart="50.00">
        <route edges="left1A1 A1A0 A0bottom0"/>
    </vehicle>
    <vehicle id="31" depart="51.67">
        <route edges="bottom0A0 A0B0 B0right0"/>
    </vehicle>
    <vehicle id="32" depart="53.33">
        <route edges="top1B1 B1B0 B0bottom1"/>
    </vehicle>
    <vehicle id="33" depart="55.00">
        <route edges="left1A1 A1A0 A0left0"/>
    </vehicle>
    <vehicle id="34" depart="56.67">
        <route edges="right0B0 B0B1 B1top1"/>
    </vehicle>
    <vehicle id="35" depart="58.33">
        <route edges="top0A1 A1B1 B1B0 B0bottom1"/>
    </vehicle>
    <vehicle id="36" depart="60.00">
        <route edges="top0A1 A1A0 A0left0"/>
    </vehicle>
    <vehicle id="37" depart="61.67">
        <route edges="right0B0 B0B1 B1top1"/>
    </vehicle>
    <vehicle id="38" depart="63.33">
        <route edges="right0B0 B0A0 A0A1 A1top0"/>
    </vehicle>
    <vehicle id="39" depart="65.00">
        <route edges="left0A0 A0B0 B0bottom1"/>
    </vehicle>
    <vehicle id="40" depart="66.67">
        <route edges="top1B1 B1B0 B0A0 A0bottom0"/>
    </vehicle>
    <vehicle id="41" depart="68.33">
        <route edges="top0A1 A1B1 B1right1"/>
    </vehicle>
    <vehicle id="42" depart="70.00">
        <route edges="top1B1 B1B0 B0right0"/>
    </vehicle>
    <vehicle id="43" depart="71.67">
        <route edges="top0A1 A1B1 B1B0 B0bottom1"/>
    </vehicle>
    <vehicle id="44" depart="73.33">
        <route edges="right0B0 B0A0 A0A1 A1top0"/>
    </vehicle>
    <vehicle id="45" depart="75.00">
        <route edges="bottom0A0 A0A1 A1B1 B1right1"/>
    </vehicle>
    <vehicle id="46" depart="76.67">
        <route edges="right0B0 B0A0 A0left0"/>
    </vehicle>
    <vehicle id="47" depart="78.33">
        <route edges="right0B0 B0A0 A0A1 A1top0"/>
    </vehicle>
    <vehicle id="48" depart="80.00">
        <route edges="left0A0 A0A1 A1left1"/>
    </vehicle>
    <vehicle id="49" depart="81.67">
        <route edges="right0B0 B0bottom1"/>
    </vehicle>
    <vehicle id="50" depart="83.33">
        <route edges="right0B0 B0A0 A0A1 A1top0"/>
    </vehicle>
    <vehicle id="51" depart="85.00">
        <route edges="bottom0A0 A0left0"/>
    </vehicle>
    <vehicle id="52" depart="86.67">
        <route edges="top0A1 A1B1 B1right1"/>
    </vehicle>
    <vehicle id="53" depart="88.33">
        <route edges="top0A1 A1B1 B1right1"/>
    </vehicle>
    <vehicle id="54" depart="90.00">
        <route edges="left0A0 A0A1 A1B1 B1right1"/>
    </vehicle>
    <vehicle id="55" depart="91.67">
        <route edges="right1B1 B1A1 A1A0 A0bottom0"/>
    </vehicle>
    <vehicle id="56" depart="93.33">
        <route edges="top0A1 A1A0 A0left0"/>
    </vehicle>
    <vehicle id="57" depart="95.00">
        <route edges="bottom0A0 A0B0 B0bottom1"/>
    </vehicle>
    <vehicle id="58" depart="96.67">
        <route edges="left0A0 A0bottom0"/>
    </vehicle>
    <vehicle id="59" depart="98.33">
        <route edges="bottom1B0 B0B1 B1A1 A1left1"/>
    </vehicle>
    <vehicle id="60" depart="100.00">
        <route edges="right1B1 B1A1 A1top0"/>
    </vehicle>
    <vehicle id="61" depart="101.67">
        <route edges="left0A0 A0A1 A1top0"/>
    </vehicle>
    <vehicle id="62" depart="103.33">
        <route edges="bottom0A0 A0A1 A1top0"/>
    </vehicle>
    <vehicle id="63" depart="105.00">
        <route edges="left1A1 A1A0 A0left0"/>
    </vehicle>
    <vehicle id="64" depart="106.67">
        <route edges="bottom0A0 A0A1 A1B1 B1top1"/>
    </vehicle>
    <vehicle id="65" depart="108.33">
        <route edges="right0B0 B0A0 A0left0"/>
    </vehicle>
    <vehicle id="66" depart="110.00">
        <route edges="right0B0 B0B1 B1right1"/>
    </vehicle>
    <vehicle id="67" depart="111.67">
        <route edges="bottom1B0 B0right0"/>
    </vehicle>
    <vehicle id="68" depart="113.33">
        <route edges="bottom1B0 B0right0"/>
    </vehicle>
    <vehicle id="69" depart="115.00">
        <route edges="right1B1 B1B0 B0bottom1"/>
    </vehicle>
    <vehicle id="70" depart="116.67">
        <route edges="bottom1B0 B0B1 B1top1"/>
    </vehicle>
    <vehicle id="71" depart="118.33">
        <route edges="top0A1 A1B1 B1B0 B0bottom1"/>
    </vehicle>
    <vehicle id="72" depart="120.00">
        <route edges="bottom1B0 B0right0"/>
    </vehicle>
    <vehicle id="73" depart="121.67">
        <route edges="left1A1 A1B1 B1B0 B0bottom1"/>
    </vehicle>
    <vehicle id="74" depart="123.33">
        <route edges="left0A0 A0B0 B0right0"/>
    </vehicle>
    <vehicle id="75" depart="125.00">
        <route edges="bottom0A0 A0A1 A1left1"/>
    </vehicle>
    <vehicle id="76" depart="126.67">
        <route edges="left0A0 A0A1 A1B1 B1right1"/>
    </vehicle>
    <vehicle id="77" depart="128.33">
        <route edges="left0A0 A0B0 B0B1 B1top1"/>
    </vehicle>
    <vehicle id="78" depart="130.00">
        <route edges="right1B1 B1A1 A1top0"/>
    </vehicle>
    <vehicle id="79" depart="131.67">
        <route edges="left0A0 A0bottom0"/>
    </vehicle>
    <vehicle id="80" depart="133.33">
        <route edges="top1B1 B1B0 B0A0 A0bottom0"/>
    </vehicle>
    <vehicle id="81" depart="135.00">
        <route edges="top0A1 A1B1 B1top1"/>
    </vehicle>
    <vehicle id="82" depart="136.67">
        <route edges="right0B0 B0A0 A0left0"/>
    </vehicle>
    <vehicle id="83" depart="138.33">
        <route edges="top0A1 A1B1 B1top1"/>
    </vehicle>
    <vehicle id="84" depart="140.00">
        <route edges="right1B1 B1B0 B0bottom1"/>
    </vehicle>
    <vehicle id="85" depart="141.67">
        <route edges="bottom1B0 B0right0"/>
    </vehicle>
    <vehicle id="86" depart="143.33">
        <route edges="left1A1 A1A0 A0left0"/>
    </vehicle>
    <vehicle id="87" depart="145.00">
        <route edges="bottom0A0 A0B0 B0right0"/>
    </vehicle>
    <vehicle id="88" depart="146.67">
        <route edges="left0A0 A0A1 A1top0"/>
    </vehicle>
    <vehicle id="89" depart="148.33">
        <route edges="left0A0 A0A1 A1B1 B1right1"/>
    </vehicle>
    <vehicle id="90" depart="150.00">
        <route edges="top1B1 B1B0 B0A0 A0bottom0"/>
    </vehicle>
    <vehicle id="91" depart="151.67">
        <route edges="bottom1B0 B0B1 B1A1 A1left1"/>
    </vehicle>
    <vehicle id="92" depart="153.33">
        <route edges="top1B1 B1right1"/>
    </vehicle>
    <vehicle id="93" depart="155.00">
        <route edges="top1B1 B1A1 A1left1"/>
    </vehicle>
    <vehicle id="94" depart="156.67">
        <route edges="top1B1 B1B0 B0right0"/>
    </vehicle>
    <vehicle id="95" depart="158.33">
        <route edges="left1A1 A1B1 B1top1"/>
    </vehicle>
    <vehicle id="96" depart="160.00">
        <route edges="bottom1B0 B0right0"/>
    </vehicle>
    <vehicle id="97" depart="161.67">
        <route edges="bottom0A0 A0left0"/>
    </vehicle>
    <vehicle id="98" depart="163.33">
        <route edges="top1B1 B1B0 B0A0 A0left0"/>
    </vehicle>
    <vehicle id="99" depart="165.00">
        <route edges="top0A1 A1B1 B1B0 B0bottom1"/>
    </vehicle>
    <vehicle id="100" depart="166.67">
        <route edges="top0A1 A1left1"/>
    </vehicle>
    <vehicle id="101" depart="168.33">
        <route edges="left0A0 A0A1 A1left1"/>
    </vehicle>
    <vehicle id="102" depart="170.00">
        <route edges="top0A1 A1B1 B1B0 B0bottom1"/>
    </vehicle>
    <vehicle id="103" depart="171.67">
        <route edges="bottom0A0 A0A1 A1B1 B1right1"/>
    </vehicle>
    <vehicle id="104" depart="173.33">
        <route edges="top0A1 A1B1 B1right1"/>
    </vehicle>
    <vehicle id="105" depart="175.00">
        <route edges="left0A0 A0B0 B0bottom1"/>
    </vehicle>
    <vehicle id="106" depart="176.67">
        <route edges="right0B0 B0A0 A0left0"/>
    </vehicle>
    <vehicle id="107" depart="178.33">
        <route edges="bottom0A0 A0A1 A1left1"/>
    </vehicle>
    <vehicle id="108" depart="180.00">
        <route edges="top1B1 B1B0 B0bottom1"/>
    </vehicle>
    <vehicle id="109" depart="181.67">
        <route edges="top1B1 B1A1 A1top0"/>
    </vehicle>
    <vehicle id="110" depart="183.33">
        <route edges="left0A0 A0A1 A1B1 B1right1"/>
    </vehicle>
    <vehicle id="111" depart="185.00">
        <route edges="top0A1 A1A0 A0bottom0"/>
    </vehicle>
    <vehicle id="112" depart="186.67">
        <route edges="right1B1 B1A1 A1A0 A0bottom0"/>
    </vehicle>
    <vehicle id="113" depart="188.33">
        <route edges="bottom0A0 A0A1 A1B1 B1top1"/>
    </vehicle>
    <vehicle id="114" depart="190.00">
        <route edges="bottom0A0 A0left0"/>
    </vehicle>
    <vehicle id="115" depart="191.67">
        <route edges="top1B1 B1A1 A1top0"/>
    </vehicle>
    <vehicle id="116" depart="193.33">
        <route edges="bottom0A0 A0left0"/>
    </vehicle>
    <vehicle id="117" depart="195.00">
        <route edges="bottom1B0 B0right0"/>
    </vehicle>
    <vehicle id="118" depart="196.67">
        <route edges="bottom0A0 A0A1 A1B1 B1top1"/>
    </vehicle>
    <vehicle id="119" depart="198.33">
        <route edges="left1A1 A1B1 B1top1"/>
    </vehicle>
    <vehicle id="120" depart="200.00">
        <route edges="top1B1 B1A1 A1left1"/>
    </vehicle>
    <vehicle id="121" depart="201.67">
        <route edges="left0A0 A0A1 A1top0"/>
    </vehicle>
    <vehicle id="122" depart="203.33">
        <route edges="bottom0A0 A0B0 B0right0"/>
    </vehicle>
    <vehicle id="123" depart="205.00">
        <route edges="top1B1 B1A1 A1left1"/>
    </vehicle>
    <vehicle id="124" depart="206.67">
        <route edges="right0B0 B0A0 A0A1 A1top0"/>
    </vehicle>
    <vehicle id="125" depart="208.33">
        <route edges="left0A0 A0bottom0"/>
    </vehicle>
    <vehicle id="126" depart="210.00">
        <route edges="top1B1 B1B0 B0A0 A0bottom0"/>
    </vehicle>
    <vehicle id="127" depart="211.67">
        <route edges="top1B1 B1B0 B0bottom1"/>
    </vehicle>
    <vehicle id="128" depart="213.33">
        <route edges="right1B1 B1B0 B0right0"/>
    </vehicle>
    <vehicle id="129" depart="215.00">
        <route edges="left0A0 A0B0 B0bottom1"/>
    </vehicle>
    <vehicle id="130" depart="216.67">
        <route edges="bottom0A0 A0A1 A1left1"/>
    </vehicle>
    <vehicle id="131" depart="218.33">
        <route edges="top1B1 B1A1 A1top0"/>
    </vehicle>
    <vehicle id="132" depart="220.00">
        <route edges="right1B1 B1B0 B0right0"/>
    </vehicle>
    <vehicle id="133" depart="221.67">
        <route edges="top1B1 B1A1 A1top0"/>
    </vehicle>
    <vehicle id="134" depart="223.33">
        <route edges="left0A0 A0A1 A1left1"/>
    </vehicle>
    <vehicle id="135" depart="225.00">
        <route edges="left0A0 A0A1 A1B1 B1right1"/>
    </vehicle>
    <vehicle id="136" depart="226.67">
        <route edges="top1B1 B1A1 A1left1"/>
    </vehicle>
    <vehicle id="137" depart="228.33">
        <route edges="left0A0 A0B0 B0bottom1"/>
    </vehicle>
    <vehicle id="138" depart="230.00">
        <route edges="right0B0 B0bottom1"/>
    </vehicle>
    <vehicle id="139" depart="231.67">
        <route edges="bottom1B0 B0A0 A0bottom0"/>
    </vehicle>
    <vehicle id="140" depart="233.33">
        <route edges="bottom1B0 B0A0 A0bottom0"/>
    </vehicle>
    <vehicle id="141" depart="235.00">
        <route edges="right0B0 B0A0 A0bottom0"/>
    </vehicle>
    <vehicle id="142" depart="236.67">
        <route edges="bottom0A0 A0B0 B0right0"/>
    </vehicle>
    <vehicle id="143" depart="238.33">
        <route edges="left0A0 A0A1 A1B1 B1right1"/>
    </vehicle>
    <vehicle id="144" depart="240.00">
        <route edges="left1A1 A1B1 B1right1"/>
    </vehicle>
    <vehicle id="145" depart="241.67">
        <route edges="top0A1 A1A0 A0bottom0"/>
    </vehicle>
    <vehicle id="146" depart="243.33">
        <route edges="top1B1 B1B0 B0A0 A0left0"/>
    </vehicle>
    <vehicle id="147" depart="245.00">
        <route edges="top0A1 A1B1 B1top1"/>
    </vehicle>
    <vehicle id="148" depart="246.67">
        <route edges="top0A1 A1left1"/>
    </vehicle>
    <vehicle id="149" depart="248.33">
        <route edges="bottom0A0 A0B0 B0bottom1"/>
    </vehicle>
    <vehicle id="150" depart="250.00">
        <route edges="top1B1 B1A1 A1left1"/>
    </vehicle>
    <vehicle id="151" depart="251.67">
        <route edges="top1B1 B1B0 B0A0 A0left0"/>
    </vehicle>
    <vehicle id="152" depart="253.33">
        <route edges="top1B1 B1B0 B0A0 A0bottom0"/>
    </vehicle>
    <vehicle id="153" depart="255.00">
        <route edges="left0A0 A0B0 B0B1 B1top1"/>
    </vehicle>
    <vehicle id="154" depart="256.67">
        <route edges="top0A1 A1B1 B1top1"/>
    </vehicle>
    <vehicle id="155" depart="258.33">
        <route edges="top0A1 A1A0 A0B0 B0right0"/>
    </vehicle>
    <vehicle id="156" depart="260.00">
        <route edges="right1B1 B1B0 B0A0 A0left0"/>
    </vehicle>
    <vehicle id="157" depart="261.67">
        <route edges="left1A1 A1A0 A0left0"/>
    </vehicle>
    <vehicle id="158" depart="263.33">
        <route edges="right1B1 B1B0 B0right0"/>
    </vehicle>
    <vehicle id="159" depart="265.00">
        <route edges="left0A0 A0bottom0"/>
    </vehicle>
    <vehicle id="160" depart="266.67">
        <route edges="top1B1 B1right1"/>
    </vehicle>
    <vehicle id="161" depart="268.33">
        <route edges="right0B0 B0bottom1"/>
    </vehicle>
    <vehicle id="162" depart="270.00">
        <route edges="left0A0 A0bottom0"/>
    </vehicle>
    <vehicle id="163" depart="271.67">
        <route edges="right1B1 B1A1 A1top0"/>
    </vehicle>
    <vehicle id="164" depart="273.33">
        <route edges="right0B0 B0A0 A0bottom0"/>
    </vehicle>
    <vehicle id="165" depart="275.00">
        <route edges="bottom1B0 B0B1 B1A1 A1left1"/>
    </vehicle>
    <vehicle id="166" depart="276.67">
        <route edges="left1A1 A1B1 B1B0 B0bottom1"/>
    </vehicle>
    <vehicle id="167" depart="278.33">
        <route edges="bottom1B0 B0A0 A0bottom0"/>
    </vehicle>
    <vehicle id="168" depart="280.00">
        <route edges="right0B0 B0bottom1"/>
    </vehicle>
    <vehicle id="169" depart="281.67">
        <route edges="right1B1 B1A1 A1top0"/>
    </vehicle>
    <vehicle id="170" depart="283.33">
        <route edges="right1B1 B1B0 B0right0"/>
    </vehicle>
    <vehicle id="171" depart="285.00">
        <route edges="bottom1B0 B0A0 A0A1 A1top0"/>
    </vehicle>
    <vehicle id="172" depart="286.67">
        <route edges="left1A1 A1A0 A0left0"/>
    </vehicle>
    <vehicle id="173" depart="288.33">
        <route edges="left1A1 A1B1 B1B0 B0bottom1"/>
    </vehicle>
    <vehicle id="174" depart="290.00">
        <route edges="left0A0 A0B0 B0right0"/>
    </vehicle>
    <vehicle id="175" depart="291.67">
        <route edges="right0B0 B0B1 B1top1"/>
    </vehicle>
    <vehicle id="176" depart="293.33">
        <route edges="bottom1B0 B0B1 B1right1"/>
    </vehicle>
    <vehicle id="177" depart="295.00">
        <route edges="top1B1 B1A1 A1left1"/>
    </vehicle>
    <vehicle id="178" depart="296.67">
        <route edges="left0A0 A0B0 B0right0"/>
    </vehicle>
    <vehicle id="179" depart="298.33">
        <route edges="right1B1 B1B0 B0bottom1"/>
    </vehicle>
    <vehicle id="180" depart="300.00">
        <route edges="top0A1 A1B1 B1top1"/>
    </vehicle>
    <vehicle id="181" depart="301.67">
        <route edges="top1B1 B1B0 B0bottom1"/>
    </vehicle>
    <vehicle id="182" depart="303.33">
        <route edges="bottom1B0 B0B1 B1A1 A1left1"/>
    </vehicle>
    <vehicle id="183" depart="305.00">
        <route edges="top0A1 A1A0 A0bottom0"/>
    </vehicle>
    <vehicle id="184" depart="306.67">
        <route edges="right1B1 B1B0 B0right0"/>
    </vehicle>
    <vehicle id="185" depart="308.33">
        <route edges="left0A0 A0B0 B0bottom1"/>
    </vehicle>
    <vehicle id="186" depart="310.00">
        <route edges="bottom1B0 B0right0"/>
    </vehicle>
    <vehicle id="187" depart="311.67">
        <route edges="bottom0A0 A0A1 A1B1 B1top1"/>
    </vehicle>
    <vehicle id="188" depart="313.33">
        <route edges="top0A1 A1A0 A0B0 B0right0"/>
    </vehicle>
    <vehicle id="189" depart="315.00">
        <route edges="left0A0 A0B0 B0B1 B1top1"/>
    </vehicle>
    <vehicle id="190" depart="316.67">
        <route edges="top1B1 B1B0 B0A0 A0left0"/>
    </vehicle>
    <vehicle id="191" depart="318.33">
        <route edges="top0A1 A1B1 B1right1"/>
    </vehicle>
    <vehicle id="192" depart="320.00">
        <route edges="right1B1 B1B0 B0right0"/>
    </vehicle>
    <vehicle id="193" depart="321.67">
        <route edges="left1A1 A1B1 B1top1"/>
    </vehicle>
    <vehicle id="194" depart="323.33">
        <route edges="top1B1 B1A1 A1top0"/>
    </vehicle>
    <vehicle id="195" depart="325.00">
        <route edges="bottom1B0 B0B1 B1A1 A1left1"/>
    </vehicle>
    <vehicle id="196" depart="326.67">
        <route edges="bottom1B0 B0B1 B1top1"/>
    </vehicle>
    <vehicle id="197" depart="328.33">
        <route edges="top1B1 B1B0 B0A0 A0bottom0"/>
    </vehicle>
    <vehicle id="198" depart="330.00">
        <route edges="right0B0 B0A0 A0A1 A1top0"/>
    </vehicle>
    <vehicle id="199" depart="331.67">
        <route edges="bottom0A0 A0A1 A1left1"/>
    </vehicle>
    <vehicle id="200" depart="333.33">
        <route edges="bottom1B0 B0right0"/>
    </vehicle>
    <vehicle id="201" depart="335.00">
        <route edges="bottom0A0 A0left0"/>
    </vehicle>
    <vehicle id="202" depart="336.67">
        <route edges="left1A1 A1A0 A0bottom0"/>
    </vehicle>
    <vehicle id="203" depart="338.33">
        <route edges="right1B1 B1B0 B0bottom1"/>
    </vehicle>
    <vehicle id="204" depart="340.00">
        <route edges="top0A1 A1A0 A0left0"/>
    </vehicle>
    <vehicle id="205" depart="341.67">
        <route edges="left0A0 A0B0 B0bottom1"/>
    </vehicle>
    <vehicle id="206" depart="343.33">
        <route edges="left0A0 A0B0 B0bottom1"/>
    </vehicle>
    <vehicle id="207" depart="345.00">
        <route edges="left0A0 A0B0 B0right0"/>
    </vehicle>
    <vehicle id="208" depart="346.67">
        <route edges="top0A1 A1B1 B1right1"/>
    </vehicle>
    <vehicle id="209" depart="348.33">
        <route edges="top1B1 B1B0 B0bottom1"/>
    </vehicle>
    <vehicle id="210" depart="350.00">
        <route edges="left1A1 A1B1 B1right1"/>
    </vehicle>
    <vehicle id="211" depart="351.67">
        <route edges="top0A1 A1B1 B1B0 B0bottom1"/>
    </vehicle>
    <vehicle id="212" depart="353.33">
        <route edges="bottom0A0 A0A1 A1B1 B1right1"/>
    </vehicle>
    <vehicle id="213" depart="355.00">
        <route edges="bottom0A0 A0B0 B0right0"/>
    </vehicle>
    <vehicle id="214" depart="356.67">
        <route edges="right0B0 B0B1 B1top1"/>
    </vehicle>
    <vehicle id="215" depart="358.33">
        <route edges="top0A1 A1B1 B1top1"/>
    </vehicle>
    <vehicle id="216" depart="360.00">
        <route edges="right0B0 B0A0 A0A1 A1left1"/>
    </vehicle>
    <vehicle id="217" depart="361.67">
        <route edges="right0B0 B0A0 A0A1 A1left1"/>
    </vehicle>
    <vehicle id="218" depart="363.33">
        <route edges="right0B0 B0A0 A0bottom0"/>
    </vehicle>
    <vehicle id="219" depart="365.00">
        <route edges="left1A1 A1top0"/>
    </vehicle>
    <vehicle id="220" depart="366.67">
        <route edges="left0A0 A0A1 A1top0"/>
    </vehicle>
    <vehicle id="221" depart="368.33">
        <route edges="top0A1 A1A0 A0B0 B0right0"/>
    </vehicle>
    <vehicle id="222" depart="370.00">
        <route edges="left1A1 A1B1 B1B0 B0right0"/>
    </vehicle>
    <vehicle id="223" depart="371.67">
        <route edges="left1A1 A1A0 A0left0"/>
    </vehicle>
    <vehicle id="224" depart="373.33">
        <route edges="bottom0A0 A0A1 A1left1"/>
    </vehicle>
    <vehicle id="225" depart="375.00">
        <route edges="right0B0 B0B1 B1top1"/>
    </vehicle>
    <vehicle id="226" depart="376.67">
        <route edges="top0A1 A1B1 B1B0 B0bottom1"/>
    </vehicle>
    <vehicle id="227" depart="378.33">
        <route edges="top1B1 B1A1 A1top0"/>
    </vehicle>
    <vehicle id="228" depart="380.00">
        <route edges="right1B1 B1top1"/>
    </vehicle>
    <vehicle id="229" depart="381.67">
        <route edges="right0B0 B0bottom1"/>
    </vehicle>
    <vehicle id="230" depart="383.33">
        <route edges="left0A0 A0bottom0"/>
    </vehicle>
    <vehicle id="231" depart="385.00">
        <route edges="left1A1 A1top0"/>
    </vehicle>
    <vehicle id="232" depart="386.67">
        <route edges="left1A1 A1B1 B1right1"/>
    </vehicle>
    <vehicle id="233" depart="388.33">
        <route edges="top1B1 B1B0 B0right0"/>
    </vehicle>
    <vehicle id="234" depart="390.00">
        <route edges="left1A1 A1B1 B1B0 B0right0"/>
    </vehicle>
    <vehicle id="235" depart="391.67">
        <route edges="right1B1 B1B0 B0right0"/>
    </vehicle>
    <vehicle id="236" depart="393.33">
        <route edges="right1B1 B1A1 A1top0"/>
    </vehicle>
    <vehicle id="237" depart="395.00">
        <route edges="right1B1 B1B0 B0right0"/>
    </vehicle>
    <vehicle id="238" depart="396.67">
        <route edges="top1B1 B1right1"/>
    </vehicle>
    <vehicle id="239" depart="398.33">
        <route edges="top0A1 A1B1 B1right1"/>
    </vehicle>
    <vehicle id="240" depart="400.00">
        <route edges="top0A1 A1B1 B1B0 B0bottom1"/>
    </vehicle>
    <vehicle id="241" depart="401.67">
        <route edges="left0A0 A0A1 A1left1"/>
    </vehicle>
    <vehicle id="242" depart="403.33">
        <route edges="right0B0 B0A0 A0left0"/>
    </vehicle>
    <vehicle id="243" depart="405.00">
        <route edges="left1A1 A1A0 A0bottom0"/>
    </vehicle>
    <vehicle id="244" depart="406.67">
        <route edges="right1B1 B1A1 A1A0 A0bottom0"/>
    </vehicle>
    <vehicle id="245" depart="408.33">
        <route edges="right0B0 B0B1 B1top1"/>
    </vehicle>
    <vehicle id="246" depart="410.00">
        <route edges="right1B1 B1A1 A1top0"/>
    </vehicle>
    <vehicle id="247" depart="411.67">
        <route edges="right1B1 B1B0 B0bottom1"/>
    </vehicle>
    <vehicle id="248" depart="413.33">
        <route edges="bottom1B0 B0A0 A0left0"/>
    </vehicle>
    <vehicle id="249" depart="415.00">
        <route edges="top1B1 B1A1 A1left1"/>
    </vehicle>
    <vehicle id="250" depart="416.67">
        <route edges="bottom0A0 A0A1 A1B1 B1right1"/>
    </vehicle>
    <vehicle id="251" depart="418.33">
        <route edges="right0B0 B0A0 A0A1 A1left1"/>
    </vehicle>
    <vehicle id="252" depart="420.00">
        <route edges="bottom1B0 B0right0"/>
    </vehicle>
    <vehicle id="253" depart="421.67">
        <route edges="left0A0 A0B0 B0bottom1"/>
    </vehicle>
    <vehicle id="254" depart="423.33">
        <route edges="bottom1B0 B0B1 B1right1"/>
    </vehicle>
    <vehicle id="255" depart="425.00">
        <route edges="top0A1 A1left1"/>
    </vehicle>
    <vehicle id="256" depart="426.67">
        <route edges="bottom1B0 B0B1 B1top1"/>
    </vehicle>
    <vehicle id="257" depart="428.33">
        <route edges="bottom0A0 A0A1 A1B1 B1top1"/>
    </vehicle>
    <vehicle id="258" depart="430.00">
        <route edges="right0B0 B0A0 A0A1 A1left1"/>
    </vehicle>
    <vehicle id="259" depart="431.67">
        <route edges="left1A1 A1B1 B1right1"/>
    </vehicle>
    <vehicle id="260" depart="433.33">
        <route edges="top0A1 A1A0 A0left0"/>
    </vehicle>
    <vehicle id="261" depart="435.00">
        <route edges="right1B1 B1B0 B0A0 A0left0"/>
    </vehicle>
    <vehicle id="262" depart="436.67">
        <route edges="top1B1 B1A1 A1top0"/>
    </vehicle>
    <vehicle id="263" depart="438.33">
        <route edges="top1B1 B1B0 B0right0"/>
    </vehicle>
    <vehicle id="264" depart="440.00">
        <route edges="right0B0 B0A0 A0A1 A1left1"/>
    </vehicle>
    <vehicle id="265" depart="441.67">
        <route edges="right0B0 B0A0 A0left0"/>
    </vehicle>
    <vehicle id="266" depart="443.33">
        <route edges="bottom1B0 B0right0"/>
    </vehicle>
    <vehicle id="267" depart="445.00">
        <route edges="left0A0 A0A1 A1B1 B1right1"/>
    </vehicle>
    <vehicle id="268" depart="446.67">
        <route edges="bottom1B0 B0right0"/>
    </vehicle>
    <vehicle id="269" depart="448.33">
        <route edges="right1B1 B1A1 A1left1"/>
    </vehicle>
    <vehicle id="270" depart="450.00">
        <route edges="bottom0A0 A0A1 A1top0"/>
    </vehicle>
    <vehicle id="271" depart="451.67">
        <route edges="left1A1 A1A0 A0bottom0"/>
    </vehicle>
    <vehicle id="272" depart="453.33">
        <route edges="bottom1B0 B0A0 A0bottom0"/>
    </vehicle>
    <vehicle id="273" depart="455.00">
        <route edges="right0B0 B0B1 B1top1"/>
    </vehicle>
    <vehicle id="274" depart="456.67">
        <route edges="bottom1B0 B0A0 A0bottom0"/>
    </vehicle>
    <vehicle id="275" depart="458.33">
        <route edges="top1B1 B1B0 B0bottom1"/>
    </vehicle>
    <vehicle id="276" depart="460.00">
        <route edges="left0A0 A0A1 A1B1 B1right1"/>
    </vehicle>
    <vehicle id="277" depart="461.67">
        <route edges="bottom0A0 A0B0 B0right0"/>
    </vehicle>
    <vehicle id="278" depart="463.33">
        <route edges="bottom0A0 A0A1 A1top0"/>
    </vehicle>
    <vehicle id="279" depart="465.00">
        <route edges="left1A1 A1top0"/>
    </vehicle>
    <vehicle id="280" depart="466.67">
        <route edges="bottom1B0 B0A0 A0left0"/>
    </vehicle>
    <vehicle id="281" depart="468.33">
        <route edges="right0B0 B0A0 A0left0"/>
    </vehicle>
    <vehicle id="282" depart="470.00">
        <route edges="right1B1 B1A1 A1left1"/>
    </vehicle>
    <vehicle id="283" depart="471.67">
        <route edges="right0B0 B0B1 B1top1"/>
    </vehicle>
    <vehicle id="284" depart="473.33">
        <route edges="top1B1 B1B0 B0A0 A0bottom0"/>
    </vehicle>
    <vehicle id="285" depart="475.00">
        <route edges="top0A1 A1B1 B1right1"/>
    </vehicle>
    <vehicle id="286" depart="476.67">
        <route edges="left0A0 A0A1 A1top0"/>
    </vehicle>
    <vehicle id="287" depart="478.33">
        <route edges="right0B0 B0B1 B1top1"/>
    </vehicle>
    <vehicle id="288" depart="480.00">
        <route edges="left1A1 A1B1 B1top1"/>
    </vehicle>
    <vehicle id="289" depart="481.67">
        <route edges="top0A1 A1A0 A0left0"/>
    </vehicle>
    <vehicle id="290" depart="483.33">
        <route edges="top1B1 B1B0 B0A0 A0bottom0"/>
    </vehicle>
    <vehicle id="291" depart="485.00">
        <route edges="bottom1B0 B0right0"/>
    </vehicle>
    <vehicle id="292" depart="486.67">
        <route edges="bottom0A0 A0A1 A1top0"/>
    </vehicle>
    <vehicle id="293" depart="488.33">
        <route edges="bottom1B0 B0A0 A0A1 A1top0"/>
    </vehicle>
    <vehicle id="294" depart="490.00">
        <route edges="top0A1 A1B1 B1top1"/>
    </vehicle>
    <vehicle id="295" depart="491.67">
        <route edges="top0A1 A1A0 A0bottom0"/>
    </vehicle>
    <vehicle id="296" depart="493.33">
        <route edges="left0A0 A0bottom0"/>
    </vehicle>
    <vehicle id="297" depart="495.00">
        <route edges="right1B1 B1B0 B0right0"/>
    </vehicle>
    <vehicle id="298" depart="496.67">
        <route edges="right1B1 B1A1 A1top0"/>
    </vehicle>
    <vehicle id="299" depart="498.33">
        <route edges="right1B1 B1top1"/>
    </vehicle>
    <vehicle id="300" depart="500.00">
        <route edges="right1B1 B1B0 B0A0 A0left0"/>
    </vehicle>
    <vehicle id="301" depart="501.67">
        <route edges="bottom0A0 A0A1 A1B1 B1top1"/>
    </vehicle>
    <vehicle id="302" depart="503.33">
        <route edges="right0B0 B0A0 A0A1 A1left1"/>
    </vehicle>
    <vehicle id="303" depart="505.00">
        <route edges="right0B0 B0bottom1"/>
    </vehicle>
    <vehicle id="304" depart="506.67">
        <route edges="right0B0 B0A0 A0bottom0"/>
    </vehicle>
    <vehicle id="305" depart="508.33">
        <route edges="left0A0 A0A1 A1top0"/>
    </vehicle>
    <vehicle id="306" depart="510.00">
        <route edges="bottom1B0 B0B1 B1top1"/>
    </vehicle>
    <vehicle id="307" depart="511.67">
        <route edges="left1A1 A1B1 B1B0 B0right0"/>
    </vehicle>
    <vehicle id="308" depart="513.33">
        <route edges="right1B1 B1B0 B0right0"/>
    </vehicle>
    <vehicle id="309" depart="515.00">
        <route edges="left0A0 A0B0 B0B1 B1top1"/>
    </vehicle>
    <vehicle id="310" depart="516.67">
        <route edges="bottom1B0 B0B1 B1top1"/>
    </vehicle>
    <vehicle id="311" depart="518.33">
        <route edges="top0A1 A1B1 B1right1"/>
    </vehicle>
    <vehicle id="312" depart="520.00">
        <route edges="left0A0 A0B0 B0B1 B1top1"/>
    </vehicle>
    <vehicle id="313" depart="521.67">
        <route edges="bottom0A0 A0B0 B0bottom1"/>
    </vehicle>
    <vehicle id="314" depart="523.33">
        <route edges="left1A1 A1A0 A0left0"/>
    </vehicle>
    <vehicle id="315" depart="525.00">
        <route edges="left1A1 A1B1 B1B0 B0right0"/>
    </vehicle>
    <vehicle id="316" depart="526.67">
        <route edges="top1B1 B1B0 B0A0 A0bottom0"/>
    </vehicle>
    <vehicle id="317" depart="528.33">
        <route edges="right0B0 B0A0 A0bottom0"/>
    </vehicle>
    <vehicle id="318" depart="530.00">
        <route edges="top0A1 A1A0 A0bottom0"/>
    </vehicle>
    <vehicle id="319" depart="531.67">
        <route edges="bottom0A0 A0A1 A1top0"/>
    </vehicle>
    <vehicle id="320" depart="533.33">
        <route edges="right1B1 B1A1 A1left1"/>
    </vehicle>
    <vehicle id="321" depart="535.00">
        <route edges="bottom1B0 B0B1 B1right1"/>
    </vehicle>
    <vehicle id="322" depart="536.67">
        <route edges="top0A1 A1B1 B1right1"/>
    </vehicle>
    <vehicle id="323" depart="538.33">
        <route edges="left0A0 A0A1 A1top0"/>
    </vehicle>
    <vehicle id="324" depart="540.00">
        <route edges="left0A0 A0A1 A1left1"/>
    </vehicle>
    <vehicle id="325" depart="541.67">
        <route edges="top0A1 A1B1 B1top1"/>
    </vehicle>
    <vehicle id="326" depart="543.33">
        <route edges="right0B0 B0A0 A0bottom0"/>
    </vehicle>
    <vehicle id="327" depart="545.00">
        <route edges="right1B1 B1A1 A1top0"/>
    </vehicle>
    <vehicle id="328" depart="546.67">
        <route edges="top1B1 B1B0 B0right0"/>
    </vehicle>
    <vehicle id="329" depart="548.33">
        <route edges="top0A1 A1A0 A0B0 B0right0"/>
    </vehicle>
    <vehicle id="330" depart="550.00">
        <route edges="right0B0 B0B1 B1top1"/>
    </vehicle>
    <vehicle id="331" depart="551.67">
        <route edges="top0A1 A1left1"/>
    </vehicle>
    <vehicle id="332" depart="553.33">
        <route edges="bottom1B0 B0B1 B1A1 A1left1"/>
    </vehicle>
    <vehicle id="333" depart="555.00">
        <route edges="right0B0 B0A0 A0bottom0"/>
    </vehicle>
    <vehicle id="334" depart="556.67">
        <route edges="left0A0 A0B0 B0bottom1"/>
    </vehicle>
    <vehicle id="335" depart="558.33">
        <route edges="bottom0A0 A0A1 A1B1 B1right1"/>
    </vehicle>
    <vehicle id="336" depart="560.00">
        <route edges="right1B1 B1A1 A1left1"/>
    </vehicle>
    <vehicle id="337" depart="561.67">
        <route edges="left0A0 A0A1 A1left1"/>
    </vehicle>
    <vehicle id="338" depart="563.33">
        <route edges="left0A0 A0B0 B0right0"/>
    </vehicle>
    <vehicle id="339" depart="565.00">
        <route edges="right0B0 B0bottom1"/>
    </vehicle>
    <vehicle id="340" depart="566.67">
        <route edges="bottom1B0 B0B1 B1top1"/>
    </vehicle>
    <vehicle id="341" depart="568.33">
        <route edges="left0A0 A0A1 A1left1"/>
    </vehicle>
    <vehicle id="342" depart="570.00">
        <route edges="bottom0A0 A0A1 A1B1 B1top1"/>
    </vehicle>
    <vehicle id="343" depart="571.67">
        <route edges="left1A1 A1B1 B1top1"/>
    </vehicle>
    <vehicle id="344" depart="573.33">
        <route edges="top0A1 A1B1 B1top1"/>
    </vehicle>
    <vehicle id="345" depart="575.00">
        <route edges="top1B1 B1right1"/>
    </vehicle>
    <vehicle id="346" depart="576.67">
        <route edges="right0B0 B0B1 B1top1"/>
    </vehicle>
    <vehicle id="347" depart="578.33">
        <route edges="top0A1 A1A0 A0B0 B0right0"/>
    </vehicle>
    <vehicle id="348" depart="580.00">
        <route edges="right1B1 B1A1 A1left1"/>
    </vehicle>
    <vehicle id="349" depart="581.67">
        <route edges="top1B1 B1B0 B0right0"/>
    </vehicle>
    <vehicle id="350" depart="583.33">
        <route edges="left1A1 A1top0"/>
    </vehicle>
    <vehicle id="351" depart="585.00">
        <route edges="top1B1 B1B0 B0bottom1"/>
    </vehicle>
    <vehicle id="352" depart="586.67">
        <route edges="bottom1B0 B0A0 A0left0"/>
    </vehicle>
    <vehicle id="353" depart="588.33">
        <route edges="right1B1 B1B0 B0bottom1"/>
    </vehicle>
    <vehicle id="354" depart="590.00">
        <route edges="top1B1 B1B0 B0A0 A0left0"/>
    </vehicle>
    <vehicle id="355" depart="591.67">
        <route edges="left1A1 A1B1 B1B0 B0right0"/>
    </vehicle>
    <vehicle id="356" depart="593.33">
        <route edges="right0B0 B0A0 A0A1 A1left1"/>
    </vehicle>
    <vehicle id="357" depart="595.00">
        <route edges="bottom0A0 A0A1 A1left1"/>
    </vehicle>
    <vehicle id="358" depart="596.67">
        <route edges="right1B1 B1B0 B0bottom1"/>
    </vehicle>
    <vehicle id="359" depart="598.33">
        <route edges="top0A1 A1A0 A0B0 B0right0"/>
    </vehicle>
    <vehicle id="360" depart="600.00">
        <route edges="bottom1B0 B0B1 B1right1"/>
    </vehicle>
    <vehicle id="361" depart="601.67">
        <route edges="bottom0A0 A0A1 A1left1"/>
    </vehicle>
    <vehicle id="362" depart="603.33">
        <route edges="top0A1 A1A0 A0B0 B0right0"/>
    </vehicle>
    <vehicle id="363" depart="605.00">
        <route edges="left0A0 A0B0 B0B1 B1top1"/>
    </vehicle>
    <vehicle id="364" depart="606.67">
        <route edges="right0B0 B0B1 B1right1"/>
    </vehicle>
    <vehicle id="365" depart="608.33">
        <route edges="top1B1 B1A1 A1top0"/>
    </vehicle>
    <vehicle id="366" depart="610.00">
        <route edges="right1B1 B1B0 B0bottom1"/>
    </vehicle>
    <vehicle id="367" depart="611.67">
        <route edges="top1B1 B1right1"/>
    </vehicle>
    <vehicle id="368" depart="613.33">
        <route edges="top1B1 B1A1 A1left1"/>
    </vehicle>
    <vehicle id="369" depart="615.00">
        <route edges="bottom1B0 B0right0"/>
    </vehicle>
    <vehicle id="370" depart="616.67">
        <route edges="top0A1 A1B1 B1B0 B0bottom1"/>
    </vehicle>
    <vehicle id="371" depart="618.33">
        <route edges="left1A1 A1top0"/>
    </vehicle>
    <vehicle id="372" depart="620.00">
        <route edges="top1B1 B1right1"/>
    </vehicle>
    <vehicle id="373" depart="621.67">
        <route edges="right0B0 B0A0 A0bottom0"/>
    </vehicle>
    <vehicle id="374" depart="623.33">
        <route edges="bottom1B0 B0B1 B1A1 A1left1"/>
    </vehicle>
    <vehicle id="375" depart="625.00">
        <route edges="right1B1 B1A1 A1A0 A0bottom0"/>
    </vehicle>
    <vehicle id="376" depart="626.67">
        <route edges="bottom0A0 A0A1 A1left1"/>
    </vehicle>
    <vehicle id="377" depart="628.33">
        <route edges="top1B1 B1B0 B0right0"/>
    </vehicle>
    <vehicle id="378" depart="630.00">
        <route edges="top1B1 B1B0 B0bottom1"/>
    </vehicle>
    <vehicle id="379" depart="631.67">
        <route edges="right0B0 B0bottom1"/>
    </vehicle>
    <vehicle id="380" depart="633.33">
        <route edges="right0B0 B0bottom1"/>
    </vehicle>
    <vehicle id="381" depart="635.00">
        <route edges="top0A1 A1B1 B1top1"/>
    </vehicle>
    <vehicle id="382" depart="636.67">
        <route edges="left1A1 A1B1 B1B0 B0right0"/>
    </vehicle>
    <vehicle id="383" depart="638.33">
        <route edges="left0A0 A0A1 A1left1"/>
    </vehicle>
    <vehicle id="384" depart="640.00">
        <route edges="right0B0 B0bottom1"/>
    </vehicle>
    <vehicle id="385" depart="641.67">
        <route edges="right0B0 B0B1 B1top1"/>
    </vehicle>
    <vehicle id="386" depart="643.33">
        <route edges="bottom1B0 B0right0"/>
    </vehicle>
    <vehicle id="387" depart="645.00">
        <route edges="top1B1 B1B0 B0right0"/>
    </vehicle>
    <vehicle id="388" depart="646.67">
        <route edges="right0B0 B0A0 A0A1 A1left1"/>
    </vehicle>
    <vehicle id="389" depart="648.33">
        <route edges="left1A1 A1B1 B1top1"/>
    </vehicle>
    <vehicle id="390" depart="650.00">
        <route edges="top1B1 B1B0 B0right0"/>
    </vehicle>
    <vehicle id="391" depart="651.67">
        <route edges="left1A1 A1B1 B1right1"/>
    </vehicle>
    <vehicle id="392" depart="653.33">
        <route edges="left0A0 A0B0 B0right0"/>
    </vehicle>
    <vehicle id="393" depart="655.00">
        <route edges="left1A1 A1A0 A0bottom0"/>
    </vehicle>
    <vehicle id="394" depart="656.67">
        <route edges="left0A0 A0A1 A1top0"/>
    </vehicle>
    <vehicle id="395" depart="658.33">
        <route edges="bottom0A0 A0left0"/>
    </vehicle>
    <vehicle id="396" depart="660.00">
        <route edges="left0A0 A0A1 A1B1 B1right1"/>
    </vehicle>
    <vehicle id="397" depart="661.67">
        <route edges="right0B0 B0A0 A0A1 A1left1"/>
    </vehicle>
    <vehicle id="398" depart="663.33">
        <route edges="top1B1 B1A1 A1left1"/>
    </vehicle>
    <vehicle id="399" depart="665.00">
        <route edges="right1B1 B1A1 A1top0"/>
    </vehicle>
    <vehicle id="400" depart="666.67">
        <route edges="right1B1 B1A1 A1top0"/>
    </vehicle>
    <vehicle id="401" depart="668.33">
        <route edges="top1B1 B1B0 B0right0"/>
    </vehicle>
    <vehicle id="402" depart="670.00">
        <route edges="bottom0A0 A0left0"/>
    </vehicle>
    <vehicle id="403" depart="671.67">
        <route edges="top1B1 B1B0 B0A0 A0left0"/>
    </vehicle>
    <vehicle id="404" depart="673.33">
        <route edges="bottom0A0 A0A1 A1left1"/>
    </vehicle>
    <vehicle id="405" depart="675.00">
        <route edges="left1A1 A1B1 B1top1"/>
    </vehicle>
    <vehicle id="406" depart="676.67">
        <route edges="left1A1 A1B1 B1B0 B0right0"/>
    </vehicle>
    <vehicle id="407" depart="678.33">
        <route edges="top0A1 A1A0 A0bottom0"/>
    </vehicle>
    <vehicle id="408" depart="680.00">
        <route edges="right0B0 B0B1 B1top1"/>
    </vehicle>
    <vehicle id="409" depart="681.67">
        <route edges="right0B0 B0bottom1"/>
    </vehicle>
    <vehicle id="410" depart="683.33">
        <route edges="left0A0 A0B0 B0B1 B1top1"/>
    </vehicle>
    <vehicle id="411" depart="685.00">
        <route edges="top1B1 B1B0 B0A0 A0bottom0"/>
    </vehicle>
    <vehicle id="412" depart="686.67">
        <route edges="right0B0 B0A0 A0A1 A1top0"/>
    </vehicle>
    <vehicle id="413" depart="688.33">
        <route edges="right1B1 B1A1 A1A0 A0bottom0"/>
    </vehicle>
    <vehicle id="414" depart="690.00">
        <route edges="left0A0 A0A1 A1left1"/>
    </vehicle>
    <vehicle id="415" depart="691.67">
        <route edges="left1A1 A1B1 B1right1"/>
    </vehicle>
    <vehicle id="416" depart="693.33">
        <route edges="top0A1 A1B1 B1right1"/>
    </vehicle>
    <vehicle id="417" depart="695.00">
        <route edges="right1B1 B1A1 A1A0 A0bottom0"/>
    </vehicle>
    <vehicle id="418" depart="696.67">
        <route edges="left1A1 A1B1 B1B0 B0right0"/>
    </vehicle>
    <vehicle id="419" depart="698.33">
        <route edges="left0A0 A0B0 B0bottom1"/>
    </vehicle>
    <vehicle id="420" depart="700.00">
        <route edges="top1B1 B1B0 B0A0 A0bottom0"/>
    </vehicle>
    <vehicle id="421" depart="701.67">
        <route edges="top0A1 A1A0 A0bottom0"/>
    </vehicle>
    <vehicle id="422" depart="703.33">
        <route edges="left1A1 A1B1 B1top1"/>
    </vehicle>
    <vehicle id="423" depart="705.00">
        <route edges="left1A1 A1B1 B1top1"/>
    </vehicle>
    <vehicle id="424" depart="706.67">
        <route edges="top1B1 B1A1 A1left1"/>
    </vehicle>
    <vehicle id="425" depart="708.33">
        <route edges="left1A1 A1B1 B1top1"/>
    </vehicle>
    <vehicle id="426" depart="710.00">
        <route edges="right0B0 B0A0 A0left0"/>
    </vehicle>
    <vehicle id="427" depart="711.67">
        <route edges="top0A1 A1left1"/>
    </vehicle>
    <vehicle id="428" depart="713.33">
        <route edges="left1A1 A1A0 A0bottom0"/>
    </vehicle>
    <vehicle id="429" depart="715.00">
        <route edges="top1B1 B1B0 B0right0"/>
    </vehicle>
    <vehicle id="430" depart="716.67">
        <route edges="left0A0 A0B0 B0bottom1"/>
    </vehicle>
    <vehicle id="431" depart="718.33">
        <route edges="left1A1 A1B1 B1right1"/>
    </vehicle>
    <vehicle id="432" depart="720.00">
        <route edges="top0A1 A1A0 A0left0"/>
    </vehicle>
    <vehicle id="433" depart="721.67">
        <route edges="left0A0 A0B0 B0right0"/>
    </vehicle>
    <vehicle id="434" depart="723.33">
        <route edges="left1A1 A1A0 A0left0"/>
    </vehicle>
    <vehicle id="435" depart="725.00">
        <route edges="right0B0 B0B1 B1top1"/>
    </vehicle>
    <vehicle id="436" depart="726.67">
        <route edges="right0B0 B0bottom1"/>
    </vehicle>
    <vehicle id="437" depart="728.33">
        <route edges="bottom1B0 B0A0 A0A1 A1top0"/>
    </vehicle>
    <vehicle id="438" depart="730.00">
        <route edges="left0A0 A0B0 B0right0"/>
    </vehicle>
    <vehicle id="439" depart="731.67">
        <route edges="left0A0 A0A1 A1top0"/>
    </vehicle>
    <vehicle id="440" depart="733.33">
        <route edges="left0A0 A0B0 B0bottom1"/>
    </vehicle>
    <vehicle id="441" depart="735.00">
        <route edges="bottom1B0 B0B1 B1top1"/>
    </vehicle>
    <vehicle id="442" depart="736.67">
        <route edges="right1B1 B1B0 B0bottom1"/>
    </vehicle>
    <vehicle id="443" depart="738.33">
        <route edges="bottom0A0 A0A1 A1left1"/>
    </vehicle>
    <vehicle id="444" depart="740.00">
        <route edges="right1B1 B1B0 B0right0"/>
    </vehicle>
    <vehicle id="445" depart="741.67">
        <route edges="top0A1 A1B1 B1top1"/>
    </vehicle>
    <vehicle id="446" depart="743.33">
        <route edges="left0A0 A0A1 A1top0"/>
    </vehicle>
    <vehicle id="447" depart="745.00">
        <route edges="bottom1B0 B0B1 B1A1 A1left1"/>
    </vehicle>
    <vehicle id="448" depart="746.67">
        <route edges="bottom0A0 A0B0 B0bottom1"/>
    </vehicle>
    <vehicle id="449" depart="748.33">
        <route edges="right1B1 B1B0 B0bottom1"/>
    </vehicle>
    <vehicle id="450" depart="750.00">
        <route edges="right1B1 B1B0 B0A0 A0left0"/>
    </vehicle>
    <vehicle id="451" depart="751.67">
        <route edges="top1B1 B1A1 A1top0"/>
    </vehicle>
    <vehicle id="452" depart="753.33">
        <route edges="left0A0 A0B0 B0bottom1"/>
    </vehicle>
    <vehicle id="453" depart="755.00">
        <route edges="bottom0A0 A0left0"/>
    </vehicle>
    <vehicle id="454" depart="756.67">
        <route edges="right1B1 B1top1"/>
    </vehicle>
    <vehicle id="455" depart="758.33">
        <route edges="left0A0 A0B0 B0bottom1"/>
    </vehicle>
    <vehicle id="456" depart="760.00">
        <route edges="right0B0 B0A0 A0bottom0"/>
    </vehicle>
    <vehicle id="457" depart="761.67">
        <route edges="left0A0 A0A1 A1B1 B1right1"/>
    </vehicle>
    <vehicle id="458" depart="763.33">
        <route edges="right1B1 B1A1 A1A0 A0bottom0"/>
    </vehicle>
    <vehicle id="459" depart="765.00">
        <route edges="bottom0A0 A0B0 B0right0"/>
    </vehicle>
    <vehicle id="460" depart="766.67">
        <route edges="bottom0A0 A0A1 A1left1"/>
    </vehicle>
    <vehicle id="461" depart="768.33">
        <route edges="left0A0 A0bottom0"/>
    </vehicle>
    <vehicle id="462" depart="770.00">
        <route edges="bottom0A0 A0left0"/>
    </vehicle>
    <vehicle id="463" depart="771.67">
        <route edges="left1A1 A1B1 B1top1"/>
    </vehicle>
    <vehicle id="464" depart="773.33">
        <route edges="right1B1 B1B0 B0A0 A0left0"/>
    </vehicle>
    <vehicle id="465" depart="775.00">
        <route edges="right1B1 B1A1 A1left1"/>
    </vehicle>
    <vehicle id="466" depart="776.67">
        <route edges="right0B0 B0A0 A0A1 A1left1"/>
    </vehicle>
    <vehicle id="467" depart="778.33">
        <route edges="top1B1 B1A1 A1left1"/>
    </vehicle>
    <vehicle id="468" depart="780.00">
        <route edges="top0A1 A1A0 A0B0 B0right0"/>
    </vehicle>
    <vehicle id="469" depart="781.67">
        <route edges="top0A1 A1B1 B1B0 B0bottom1"/>
    </vehicle>
    <vehicle id="470" depart="783.33">
        <route edges="right1B1 B1B0 B0bottom1"/>
    </vehicle>
    <vehicle id="471" depart="785.00">
        <route edges="right0B0 B0bottom1"/>
    </vehicle>
    <vehicle id="472" depart="786.67">
        <route edges="right0B0 B0A0 A0A1 A1top0"/>
    </vehicle>
    <vehicle id="473" depart="788.33">
        <route edges="top1B1 B1B0 B0right0"/>
    </vehicle>
    <vehicle id="474" depart="790.00">
        <route edges="right0B0 B0A0 A0bottom0"/>
    </vehicle>
    <vehicle id="475" depart="791.67">
        <route edges="right0B0 B0A0 A0left0"/>
    </vehicle>
    <vehicle id="476" depart="793.33">
        <route edges="bottom1B0 B0A0 A0A1 A1top0"/>
    </vehicle>
    <vehicle id="477" depart="795.00">
        <route edges="right0B0 B0A0 A0A1 A1left1"/>
    </vehicle>
    <vehicle id="478" depart="796.67">
        <route edges="left0A0 A0B0 B0bottom1"/>
    </vehicle>
    <vehicle id="479" depart="798.33">
        <route edges="left1A1 A1top0"/>
    </vehicle>
    <vehicle id="480" depart="800.00">
        <route edges="bottom0A0 A0A1 A1left1"/>
    </vehicle>
    <vehicle id="481" depart="801.67">
        <route edges="right1B1 B1B0 B0bottom1"/>
    </vehicle>
    <vehicle id="482" depart="803.33">
        <route edges="right0B0 B0B1 B1right1"/>
    </vehicle>
    <vehicle id="483" depart="805.00">
        <route edges="right1B1 B1B0 B0right0"/>
    </vehicle>
    <vehicle id="484" depart="806.67">
        <route edges="bottom0A0 A0A1 A1left1"/>
    </vehicle>
    <vehicle id="485" depart="808.33">
        <route edges="right1B1 B1B0 B0A0 A0left0"/>
    </vehicle>
    <vehicle id="486" depart="810.00">
        <route edges="top1B1 B1B0 B0A0 A0left0"/>
    </vehicle>
    <vehicle id="487" depart="811.67">
        <route edges="top1B1 B1B0 B0A0 A0left0"/>
    </vehicle>
    <vehicle id="488" depart="813.33">
        <route edges="top0A1 A1B1 B1right1"/>
    </vehicle>
    <vehicle id="489" depart="815.00">
        <route edges="left0A0 A0B0 B0B1 B1top1"/>
    </vehicle>
    <vehicle id="490" depart="816.67">
        <route edges="bottom1B0 B0B1 B1right1"/>
    </vehicle>
    <vehicle id="491" depart="818.33">
        <route edges="left1A1 A1top0"/>
    </vehicle>
    <vehicle id="492" depart="820.00">
        <route edges="bottom0A0 A0B0 B0bottom1"/>
    </vehicle>
    <vehicle id="493" depart="821.67">
        <route edges="left0A0 A0B0 B0right0"/>
    </vehicle>
    <vehicle id="494" depart="823.33">
        <route edges="top0A1 A1B1 B1B0 B0bottom1"/>
    </vehicle>
    <vehicle id="495" depart="825.00">
        <route edges="bottom0A0 A0A1 A1B1 B1top1"/>
    </vehicle>
    <vehicle id="496" depart="826.67">
        <route edges="top1B1 B1B0 B0right0"/>
    </vehicle>
    <vehicle id="497" depart="828.33">
        <route edges="left1A1 A1B1 B1B0 B0bottom1"/>
    </vehicle>
    <vehicle id="498" depart="830.00">
        <route edges="top1B1 B1A1 A1top0"/>
    </vehicle>
    <vehicle id="499" depart="831.67">
        <route edges="top0A1 A1B1 B1B0 B0bottom1"/>
    </vehicle>
    <vehicle id="500" depart="833.33">
        <route edges="left1A1 A1B1 B1top1"/>
    </vehicle>
    <vehicle id="501" depart="835.00">
        <route edges="left1A1 A1B1 B1B0 B0bottom1"/>
    </vehicle>
    <vehicle id="502" depart="836.67">
        <route edges="bottom0A0 A0A1 A1top0"/>
    </vehicle>
    <vehicle id="503" depart="838.33">
        <route edges="bottom0A0 A0B0 B0right0"/>
    </vehicle>
    <vehicle id="504" depart="840.00">
        <route edges="bottom0A0 A0left0"/>
    </vehicle>
    <vehicle id="505" depart="841.67">
        <route edges="right0B0 B0A0 A0A1 A1left1"/>
    </vehicle>
    <vehicle id="506" depart="843.33">
        <route edges="left0A0 A0B0 B0B1 B1top1"/>
    </vehicle>
    <vehicle id="507" depart="845.00">
        <route edges="top1B1 B1B0 B0right0"/>
    </vehicle>
    <vehicle id="508" depart="846.67">
        <route edges="top0A1 A1B1 B1right1"/>
    </vehicle>
    <vehicle id="509" depart="848.33">
        <route edges="bottom1B0 B0B1 B1right1"/>
    </vehicle>
    <vehicle id="510" depart="850.00">
        <route edges="top0A1 A1B1 B1top1"/>
    </vehicle>
    <vehicle id="511" depart="851.67">
        <route edges="left0A0 A0B0 B0B1 B1top1"/>
    </vehicle>
    <vehicle id="512" depart="853.33">
        <route edges="left0A0 A0B0 B0right0"/>
    </vehicle>
    <vehicle id="513" depart="855.00">
        <route edges="top1B1 B1right1"/>
    </vehicle>
    <vehicle id="514" depart="856.67">
        <route edges="bottom0A0 A0A1 A1top0"/>
    </vehicle>
    <vehicle id="515" depart="858.33">
        <route edges="right1B1 B1B0 B0right0"/>
    </vehicle>
    <vehicle id="516" depart="860.00">
        <route edges="right0B0 B0A0 A0bottom0"/>
    </vehicle>
    <vehicle id="517" depart="861.67">
        <route edges="right1B1 B1top1"/>
    </vehicle>
    <vehicle id="518" depart="863.33">
        <route edges="bottom1B0 B0right0"/>
    </vehicle>
    <vehicle id="519" depart="865.00">
        <route edges="right1B1 B1top1"/>
    </vehicle>
    <vehicle id="520" depart="866.67">
        <route edges="bottom0A0 A0A1 A1B1 B1top1"/>
    </vehicle>
    <vehicle id="521" depart="868.33">
        <route edges="left1A1 A1B1 B1right1"/>
    </vehicle>
    <vehicle id="522" depart="870.00">
        <route edges="bottom1B0 B0right0"/>
    </vehicle>
    <vehicle id="523" depart="871.67">
        <route edges="bottom0A0 A0A1 A1left1"/>
    </vehicle>
    <vehicle id="524" depart="873.33">
        <route edges="top1B1 B1B0 B0right0"/>
    </vehicle>
    <vehicle id="525" depart="875.00">
        <route edges="left1A1 A1top0"/>
    </vehicle>
    <vehicle id="526" depart="876.67">
        <route edges="top0A1 A1A0 A0B0 B0right0"/>
    </vehicle>
    <vehicle id="527" depart="878.33">
        <route edges="bottom1B0 B0A0 A0A1 A1top0"/>
    </vehicle>
    <vehicle id="528" depart="880.00">
        <route edges="right0B0 B0bottom1"/>
    </vehicle>
    <vehicle id="529" depart="881.67">
        <route edges="top1B1 B1right1"/>
    </vehicle>
    <vehicle id="530" depart="883.33">
        <route edges="bottom1B0 B0A0 A0A1 A1top0"/>
    </vehicle>
    <vehicle id="531" depart="885.00">
        <route edges="bottom0A0 A0left0"/>
    </vehicle>
    <vehicle id="532" depart="886.67">
        <route edges="top0A1 A1A0 A0B0 B0right0"/>
    </vehicle>
    <vehicle id="533" depart="888.33">
        <route edges="top0A1 A1left1"/>
    </vehicle>
    <vehicle id="534" depart="890.00">
        <route edges="bottom1B0 B0B1 B1top1"/>
    </vehicle>
    <vehicle id="535" depart="891.67">
        <route edges="top0A1 A1B1 B1top1"/>
    </vehicle>
    <vehicle id="536" depart="893.33">
        <route edges="bottom0A0 A0A1 A1top0"/>
    </vehicle>
    <vehicle id="537" depart="895.00">
        <route edges="right1B1 B1B0 B0right0"/>
    </vehicle>
    <vehicle id="538" depart="896.67">
        <route edges="top1B1 B1B0 B0bottom1"/>
    </vehicle>
    <vehicle id="539" depart="898.33">
        <route edges="left1A1 A1A0 A0bottom0"/>
    </vehicle>
    <vehicle id="540" depart="900.00">
        <route edges="top0A1 A1B1 B1top1"/>
    </vehicle>
    <vehicle id="541" depart="901.67">
        <route edges="top1B1 B1B0 B0right0"/>
    </vehicle>
    <vehicle id="542" depart="903.33">
        <route edges="top0A1 A1B1 B1top1"/>
    </vehicle>
    <vehicle id="543" depart="905.00">
        <route edges="top1B1 B1B0 B0A0 A0left0"/>
    </vehicle>
    <vehicle id="544" depart="906.67">
        <route edges="right0B0 B0bottom1"/>
    </vehicle>
    <vehicle id="545" depart="908.33">
        <route edges="left1A1 A1B1 B1right1"/>
    </vehicle>
    <vehicle id="546" depart="910.00">
        <route edges="top1B1 B1B0 B0right0"/>
    </vehicle>
    <vehicle id="547" depart="911.67">
        <route edges="right1B1 B1B0 B0right0"/>
    </vehicle>
    <vehicle id="548" depart="913.33">
        <route edges="right1B1 B1B0 B0bottom1"/>
    </vehicle>
    <vehicle id="549" depart="915.00">
        <route edges="bottom1B0 B0B1 B1right1"/>
    </vehicle>
    <vehicle id="550" depart="916.67">
        <route edges="bottom0A0 A0B0 B0right0"/>
    </vehicle>
    <vehicle id="551" depart="918.33">
        <route edges="left1A1 A1B1 B1B0 B0bottom1"/>
    </vehicle>
    <vehicle id="552" depart="920.00">
        <route edges="right1B1 B1A1 A1top0"/>
    </vehicle>
    <vehicle id="553" depart="921.67">
        <route edges="top1B1 B1B0 B0A0 A0left0"/>
    </vehicle>
    <vehicle id="554" depart="923.33">
        <route edges="bottom0A0 A0A1 A1B1 B1top1"/>
    </vehicle>
    <vehicle id="555" depart="925.00">
        <route edges="left0A0 A0A1 A1left1"/>
    </vehicle>
    <vehicle id="556" depart="926.67">
        <route edges="left1A1 A1B1 B1B0 B0bottom1"/>
    </vehicle>
    <vehicle id="557" depart="928.33">
        <route edges="top1B1 B1B0 B0right0"/>
    </vehicle>
    <vehicle id="558" depart="930.00">
        <route edges="left0A0 A0B0 B0bottom1"/>
    </vehicle>
    <vehicle id="559" depart="931.67">
        <route edges="left1A1 A1B1 B1B0 B0bottom1"/>
    </vehicle>
    <vehicle id="560" depart="933.33">
        <route edges="left1A1 A1A0 A0left0"/>
    </vehicle>
    <vehicle id="561" depart="935.00">
        <route edges="left1A1 A1top0"/>
    </vehicle>
    <vehicle id="562" depart="936.67">
        <route edges="bottom1B0 B0B1 B1right1"/>
    </vehicle>
    <vehicle id="563" depart="938.33">
        <route edges="right0B0 B0B1 B1right1"/>
    </vehicle>
    <vehicle id="564" depart="940.00">
        <route edges="top0A1 A1B1 B1B0 B0bottom1"/>
    </vehicle>
    <vehicle id="565" depart="941.67">
        <route edges="right1B1 B1A1 A1left1"/>
    </vehicle>
    <vehicle id="566" depart="943.33">
        <route edges="bottom1B0 B0B1 B1A1 A1left1"/>
    </vehicle>
    <vehicle id="567" depart="945.00">
        <route edges="left0A0 A0A1 A1left1"/>
    </vehicle>
    <vehicle id="568" depart="946.67">
        <route edges="left1A1 A1A0 A0left0"/>
    </vehicle>
    <vehicle id="569" depart="948.33">
        <route edges="bottom1B0 B0B1 B1A1 A1left1"/>
    </vehicle>
    <vehicle id="570" depart="950.00">
        <route edges="bottom1B0 B0B1 B1right1"/>
    </vehicle>
    <vehicle id="571" depart="951.67">
        <route edges="right0B0 B0A0 A0left0"/>
    </vehicle>
    <vehicle id="572" depart="953.33">
        <route edges="left1A1 A1B1 B1right1"/>
    </vehicle>
    <vehicle id="573" depart="955.00">
        <route edges="right0B0 B0bottom1"/>
    </vehicle>
    <vehicle id="574" depart="956.67">
        <route edges="left1A1 A1A0 A0left0"/>
    </vehicle>
    <vehicle id="575" depart="958.33">
        <route edges="right1B1 B1A1 A1A0 A0bottom0"/>
    </vehicle>
    <vehicle id="576" depart="960.00">
        <route edges="top0A1 A1A0 A0bottom0"/>
    </vehicle>
    <vehicle id="577" depart="961.67">
        <route edges="right1B1 B1A1 A1top0"/>
    </vehicle>
    <vehicle id="578" depart="963.33">
        <route edges="right1B1 B1B0 B0bottom1"/>
    </vehicle>
    <vehicle id="579" depart="965.00">
        <route edges="bottom0A0 A0left0"/>
    </vehicle>
    <vehicle id="580" depart="966.67">
        <route edges="right1B1 B1top1"/>
    </vehicle>
    <vehicle id="581" depart="968.33">
        <route edges="left0A0 A0A1 A1B1 B1right1"/>
    </vehicle>
    <vehicle id="582" depart="970.00">
        <route edges="bottom1B0 B0right0"/>
    </vehicle>
    <vehicle id="583" depart="971.67">
        <route edges="left0A0 A0B0 B0bottom1"/>
    </vehicle>
    <vehicle id="584" depart="973.33">
        <route edges="bottom0A0 A0A1 A1B1 B1right1"/>
    </vehicle>
    <vehicle id="585" depart="975.00">
        <route edges="bottom1B0 B0A0 A0A1 A1top0"/>
    </vehicle>
    <vehicle id="586" depart="976.67">
        <route edges="left0A0 A0A1 A1B1 B1right1"/>
    </vehicle>
    <vehicle id="587" depart="978.33">
        <route edges="right0B0 B0bottom1"/>
    </vehicle>
    <vehicle id="588" depart="980.00">
        <route edges="top0A1 A1left1"/>
    </vehicle>
    <vehicle id="589" depart="981.67">
        <route edges="bottom0A0 A0A1 A1B1 B1right1"/>
    </vehicle>
    <vehicle id="590" depart="983.33">
        <route edges="left0A0 A0A1 A1B1 B1right1"/>
    </vehicle>
    <vehicle id="591" depart="985.00">
        <route edges="top1B1 B1B0 B0right0"/>
    </vehicle>
    <vehicle id="592" depart="986.67">
        <route edges="bottom0A0 A0A1 A1B1 B1right1"/>
    </vehicle>
    <vehicle id="593" depart="988.33">
        <route edges="right1B1 B1B0 B0A0 A0left0"/>
    </vehicle>
    <vehicle id="594" depart="990.00">
        <route edges="bottom0A0 A0A1 A1B1 B1top1"/>
    </vehicle>
    <vehicle id="595" depart="991.67">
        <route edges="left1A1 A1B1 B1top1"/>
    </vehicle>
    <vehicle id="596" depart="993.33">
        <route edges="bottom1B0 B0right0"/>
    </vehicle>
    <vehicle id="597" depart="995.00">
        <route edges="left0A0 A0bottom0"/>
    </vehicle>
    <vehicle id="598" depart="996.67">
        <route edges="bottom0A0 A0left0"/>
    </vehicle>
    <vehicle id="599" depart="998.33">
        <route edges="left1A1 A1B1 B1B0 B0bottom1"/>
    </vehicle>
    <vehicle id="600" depart="1000.00">
        <route edges="left0A0 A0B0 B0right0"/>
    </vehicle>
    <vehicle id="601" depart="1001.67">
        <route edges="right1B1 B1top1"/>
    </vehicle>
    <vehicle id="602" depart="1003.33">
        <route edges="right0B0 B0B1 B1right1"/>
    </vehicle>
    <vehicle id="603" depart="1005.00">
        <route edges="top1B1 B1right1"/>
    </vehicle>
    <vehicle id="604" depart="1006.67">
        <route edges="bottom0A0 A0A1 A1B1 B1right1"/>
    </vehicle>
    <vehicle id="605" depart="1008.33">
        <route edges="left1A1 A1A0 A0bottom0"/>
    </vehicle>
    <vehicle id="606" depart="1010.00">
        <route edges="bottom1B0 B0B1 B1right1"/>
    </vehicle>
    <vehicle id="607" depart="1011.67">
        <route edges="right0B0 B0B1 B1top1"/>
    </vehicle>
    <vehicle id="608" depart="1013.33">
        <route edges="top1B1 B1B0 B0A0 A0bottom0"/>
    </vehicle>
    <vehicle id="609" depart="1015.00">
        <route edges="right1B1 B1A1 A1A0 A0bottom0"/>
    </vehicle>
    <vehicle id="610" depart="1016.67">
        <route edges="left1A1 A1top0"/>
    </vehicle>
    <vehicle id="611" depart="1018.33">
        <route edges="top1B1 B1B0 B0bottom1"/>
    </vehicle>
    <vehicle id="612" depart="1020.00">
        <route edges="right0B0 B0A0 A0left0"/>
    </vehicle>
    <vehicle id="613" depart="1021.67">
        <route edges="left0A0 A0B0 B0B1 B1top1"/>
    </vehicle>
    <vehicle id="614" depart="1023.33">
        <route edges="top1B1 B1right1"/>
    </vehicle>
    <vehicle id="615" depart="1025.00">
        <route edges="bottom0A0 A0A1 A1B1 B1top1"/>
    </vehicle>
    <vehicle id="616" depart="1026.67">
        <route edges="left1A1 A1B1 B1right1"/>
    </vehicle>
    <vehicle id="617" depart="1028.33">
        <route edges="bottom1B0 B0A0 A0left0"/>
    </vehicle>
    <vehicle id="618" depart="1030.00">
        <route edges="top1B1 B1A1 A1left1"/>
    </vehicle>
    <vehicle id="619" depart="1031.67">
        <route edges="bottom0A0 A0B0 B0bottom1"/>
    </vehicle>
    <vehicle id="620" depart="1033.33">
        <route edges="top1B1 B1right1"/>
    </vehicle>
    <vehicle id="621" depart="1035.00">
        <route edges="left1A1 A1B1 B1top1"/>
    </vehicle>
    <vehicle id="622" depart="1036.67">
        <route edges="top0A1 A1B1 B1right1"/>
    </vehicle>
    <vehicle id="623" depart="1038.33">
        <route edges="right1B1 B1A1 A1top0"/>
    </vehicle>
    <vehicle id="624" depart="1040.00">
        <route edges="top1B1 B1A1 A1top0"/>
    </vehicle>
    <vehicle id="625" depart="1041.67">
        <route edges="top1B1 B1B0 B0bottom1"/>
    </vehicle>
    <vehicle id="626" depart="1043.33">
        <route edges="top1B1 B1A1 A1top0"/>
    </vehicle>
    <vehicle id="627" depart="1045.00">
        <route edges="left1A1 A1B1 B1B0 B0bottom1"/>
    </vehicle>
    <vehicle id="628" depart="1046.67">
        <route edges="right0B0 B0B1 B1right1"/>
    </vehicle>
    <vehicle id="629" depart="1048.33">
        <route edges="left0A0 A0A1 A1B1 B1right1"/>
    </vehicle>
    <vehicle id="630" depart="1050.00">
        <route edges="top0A1 A1B1 B1right1"/>
    </vehicle>
    <vehicle id="631" depart="1051.67">
        <route edges="left1A1 A1B1 B1top1"/>
    </vehicle>
    <vehicle id="632" depart="1053.33">
        <route edges="top0A1 A1B1 B1B0 B0bottom1"/>
    </vehicle>
    <vehicle id="633" depart="1055.00">
        <route edges="bottom0A0 A0B0 B0bottom1"/>
    </vehicle>
    <vehicle id="634" depart="1056.67">
        <route edges="bottom0A0 A0A1 A1B1 B1top1"/>
    </vehicle>
    <vehicle id="635" depart="1058.33">
        <route edges="left0A0 A0A1 A1left1"/>
    </vehicle>
    <vehicle id="636" depart="1060.00">
        <route edges="right0B0 B0A0 A0A1 A1top0"/>
    </vehicle>
    <vehicle id="637" depart="1061.67">
        <route edges="left1A1 A1B1 B1B0 B0bottom1"/>
    </vehicle>
    <vehicle id="638" depart="1063.33">
        <route edges="top0A1 A1A0 A0bottom0"/>
    </vehicle>
    <vehicle id="639" depart="1065.00">
        <route edges="bottom1B0 B0B1 B1A1 A1left1"/>
    </vehicle>
    <vehicle id="640" depart="1066.67">
        <route edges="bottom1B0 B0B1 B1top1"/>
    </vehicle>
    <vehicle id="641" depart="1068.33">
        <route edges="bottom1B0 B0A0 A0bottom0"/>
    </vehicle>
    <vehicle id="642" depart="1070.00">
        <route edges="left0A0 A0B0 B0bottom1"/>
    </vehicle>
    <vehicle id="643" depart="1071.67">
        <route edges="top0A1 A1B1 B1top1"/>
    </vehicle>
    <vehicle id="644" depart="1073.33">
        <route edges="top0A1 A1B1 B1B0 B0bottom1"/>
    </vehicle>
    <vehicle id="645" depart="1075.00">
        <route edges="left0A0 A0B0 B0B1 B1top1"/>
    </vehicle>
    <vehicle id="646" depart="1076.67">
        <route edges="right0B0 B0bottom1"/>
    </vehicle>
    <vehicle id="647" depart="1078.33">
        <route edges="right0B0 B0A0 A0bottom0"/>
    </vehicle>
    <vehicle id="648" depart="1080.00">
        <route edges="bottom1B0 B0B1 B1top1"/>
    </vehicle>
    <vehicle id="649" depart="1081.67">
        <route edges="left0A0 A0bottom0"/>
    </vehicle>
    <vehicle id="650" depart="1083.33">
        <route edges="left0A0 A0B0 B0right0"/>
    </vehicle>
    <vehicle id="651" depart="1085.00">
        <route edges="left0A0 A0A1 A1top0"/>
    </vehicle>
    <vehicle id="652" depart="1086.67">
        <route edges="right1B1 B1A1 A1left1"/>
    </vehicle>
    <vehicle id="653" depart="1088.33">
        <route edges="top0A1 A1B1 B1top1"/>
    </vehicle>
    <vehicle id="654" depart="1090.00">
        <route edges="top0A1 A1A0 A0bottom0"/>
    </vehicle>
    <vehicle id="655" depart="1091.67">
        <route edges="left0A0 A0B0 B0B1 B1top1"/>
    </vehicle>
    <vehicle id="656" depart="1093.33">
        <route edges="top0A1 A1A0 A0left0"/>
    </vehicle>
    <vehicle id="657" depart="1095.00">
        <route edges="right1B1 B1A1 A1A0 A0bottom0"/>
    </vehicle>
    <vehicle id="658" depart="1096.67">
        <route edges="left0A0 A0B0 B0right0"/>
    </vehicle>
    <vehicle id="659" depart="1098.33">
        <route edges="top1B1 B1B0 B0A0 A0bottom0"/>
    </vehicle>
    <vehicle id="660" depart="1100.00">
        <route edges="top1B1 B1B0 B0A0 A0left0"/>
    </vehicle>
    <vehicle id="661" depart="1101.67">
        <route edges="bottom0A0 A0left0"/>
    </vehicle>
    <vehicle id="662" depart="1103.33">
        <route edges="right0B0 B0A0 A0bottom0"/>
    </vehicle>
    <vehicle id="663" depart="1105.00">
        <route edges="bottom0A0 A0A1 A1B1 B1top1"/>
    </vehicle>
    <vehicle id="664" depart="1106.67">
        <route edges="left0A0 A0B0 B0B1 B1top1"/>
    </vehicle>
    <vehicle id="665" depart="1108.33">
        <route edges="right1B1 B1B0 B0A0 A0left0"/>
    </vehicle>
    <vehicle id="666" depart="1110.00">
        <route edges="top1B1 B1B0 B0A0 A0bottom0"/>
    </vehicle>
    <vehicle id="667" depart="1111.67">
        <route edges="top1B1 B1B0 B0A0 A0bottom0"/>
    </vehicle>
    <vehicle id="668" depart="1113.33">
        <route edges="left0A0 A0B0 B0bottom1"/>
    </vehicle>
    <vehicle id="669" depart="1115.00">
        <route edges="bottom0A0 A0A1 A1B1 B1right1"/>
    </vehicle>
    <vehicle id="670" depart="1116.67">
        <route edges="bottom0A0 A0A1 A1B1 B1right1"/>
    </vehicle>
    <vehicle id="671" depart="1118.33">
        <route edges="bottom0A0 A0B0 B0bottom1"/>
    </vehicle>
    <vehicle id="672" depart="1120.00">
        <route edges="bottom1B0 B0B1 B1A1 A1left1"/>
    </vehicle>
    <vehicle id="673" depart="1121.67">
        <route edges="left1A1 A1B1 B1B0 B0right0"/>
    </vehicle>
    <vehicle id="674" depart="1123.33">
        <route edges="bottom1B0 B0A0 A0left0"/>
    </vehicle>
    <vehicle id="675" depart="1125.00">
        <route edges="right1B1 B1A1 A1left1"/>
    </vehicle>
    <vehicle id="676" depart="1126.67">
        <route edges="top1B1 B1A1 A1top0"/>
    </vehicle>
    <vehicle id="677" depart="1128.33">
        <route edges="left1A1 A1A0 A0bottom0"/>
    </vehicle>
    <vehicle id="678" depart="1130.00">
        <route edges="right1B1 B1B0 B0right0"/>
    </vehicle>
    <vehicle id="679" depart="1131.67">
        <route edges="top1B1 B1A1 A1top0"/>
    </vehicle>
    <vehicle id="680" depart="1133.33">
        <route edges="right1B1 B1A1 A1left1"/>
    </vehicle>
    <vehicle id="681" depart="1135.00">
        <route edges="bottom0A0 A0A1 A1top0"/>
    </vehicle>
    <vehicle id="682" depart="1136.67">
        <route edges="top1B1 B1right1"/>
    </vehicle>
    <vehicle id="683" depart="1138.33">
        <route edges="right0B0 B0bottom1"/>
    </vehicle>
    <vehicle id="684" depart="1140.00">
        <route edges="right0B0 B0A0 A0A1 A1top0"/>
    </vehicle>
    <vehicle id="685" depart="1141.67">
        <route edges="right1B1 B1B0 B0bottom1"/>
    </vehicle>
    <vehicle id="686" depart="1143.33">
        <route edges="left1A1 A1B1 B1right1"/>
    </vehicle>
    <vehicle id="687" depart="1145.00">
        <route edges="right1B1 B1B0 B0bottom1"/>
    </vehicle>
    <vehicle id="688" depart="1146.67">
        <route edges="right0B0 B0B1 B1right1"/>
    </vehicle>
    <vehicle id="689" depart="1148.33">
        <route edges="right0B0 B0A0 A0A1 A1left1"/>
    </vehicle>
    <vehicle id="690" depart="1150.00">
        <route edges="left0A0 A0B0 B0bottom1"/>
    </vehicle>
    <vehicle id="691" depart="1151.67">
        <route edges="bottom0A0 A0A1 A1top0"/>
    </vehicle>
    <vehicle id="692" depart="1153.33">
        <route edges="top1B1 B1B0 B0A0 A0left0"/>
    </vehicle>
    <vehicle id="693" depart="1155.00">
        <route edges="left1A1 A1B1 B1B0 B0right0"/>
    </vehicle>
    <vehicle id="694" depart="1156.67">
        <route edges="top1B1 B1B0 B0right0"/>
    </vehicle>
    <vehicle id="695" depart="1158.33">
        <route edges="right1B1 B1A1 A1top0"/>
    </vehicle>
    <vehicle id="696" depart="1160.00">
        <route edges="left1A1 A1B1 B1B0 B0right0"/>
    </vehicle>
    <vehicle id="697" depart="1161.67">
        <route edges="left0A0 A0A1 A1B1 B1right1"/>
    </vehicle>
    <vehicle id="698" depart="1163.33">
        <route edges="bottom0A0 A0A1 A1B1 B1right1"/>
    </vehicle>
    <vehicle id="699" depart="1165.00">
        <route edges="right1B1 B1A1 A1left1"/>
    </vehicle>
    <vehicle id="700" depart="1166.67">
        <route edges="bottom0A0 A0A1 A1left1"/>
    </vehicle>
    <vehicle id="701" depart="1168.33">
        <route edges="right0B0 B0B1 B1right1"/>
    </vehicle>
    <vehicle id="702" depart="1170.00">
        <route edges="top0A1 A1A0 A0left0"/>
    </vehicle>
    <vehicle id="703" depart="1171.67">
        <route edges="top1B1 B1B0 B0right0"/>
    </vehicle>
    <vehicle id="704" depart="1173.33">
        <route edges="bottom1B0 B0right0"/>
    </vehicle>
    <vehicle id="705" depart="1175.00">
        <route edges="top1B1 B1B0 B0bottom1"/>
    </vehicle>
    <vehicle id="706" depart="1176.67">
        <route edges="bottom1B0 B0B1 B1top1"/>
    </vehicle>
    <vehicle id="707" depart="1178.33">
        <route edges="right1B1 B1B0 B0A0 A0left0"/>
    </vehicle>
    <vehicle id="708" depart="1180.00">
        <route edges="top0A1 A1B1 B1B0 B0bottom1"/>
    </vehicle>
    <vehicle id="709" depart="1181.67">
        <route edges="right0B0 B0A0 A0A1 A1left1"/>
    </vehicle>
    <vehicle id="710" depart="1183.33">
        <route edges="left0A0 A0A1 A1top0"/>
    </vehicle>
    <vehicle id="711" depart="1185.00">
        <route edges="right0B0 B0A0 A0A1 A1top0"/>
    </vehicle>
    <vehicle id="712" depart="1186.67">
        <route edges="top0A1 A1A0 A0bottom0"/>
    </vehicle>
    <vehicle id="713" depart="1188.33">
        <route edges="bottom1B0 B0B1 B1top1"/>
    </vehicle>
    <vehicle id="714" depart="1190.00">
        <route edges="right0B0 B0bottom1"/>
    </vehicle>
    <vehicle id="715" depart="1191.67">
        <route edges="right1B1 B1B0 B0A0 A0left0"/>
    </vehicle>
    <vehicle id="716" depart="1193.33">
        <route edges="left1A1 A1A0 A0left0"/>
    </vehicle>
    <vehicle id="717" depart="1195.00">
        <route edges="bottom1B0 B0B1 B1top1"/>
    </vehicle>
    <vehicle id="718" depart="1196.67">
        <route edges="right1B1 B1top1"/>
    </vehicle>
    <vehicle id="719" depart="1198.33">
        <route edges="bottom0A0 A0B0 B0right0"/>
    </vehicle>
    <vehicle id="720" depart="1200.00">
        <route edges="left0A0 A0A1 A1top0"/>
    </vehicle>
    <vehicle id="721" depart="1201.67">
        <route edges="right1B1 B1A1 A1A0 A0bottom0"/>
    </vehicle>
    <vehicle id="722" depart="1203.33">
        <route edges="left0A0 A0B0 B0bottom1"/>
    </vehicle>
    <vehicle id="723" depart="1205.00">
        <route edges="top0A1 A1B1 B1B0 B0bottom1"/>
    </vehicle>
    <vehicle id="724" depart="1206.67">
        <route edges="left0A0 A0B0 B0bottom1"/>
    </vehicle>
    <vehicle id="725" depart="1208.33">
        <route edges="right0B0 B0A0 A0A1 A1left1"/>
    </vehicle>
    <vehicle id="726" depart="1210.00">
        <route edges="right0B0 B0A0 A0A1 A1left1"/>
    </vehicle>
    <vehicle id="727" depart="1211.67">
        <route edges="bottom0A0 A0A1 A1left1"/>
    </vehicle>
    <vehicle id="728" depart="1213.33">
        <route edges="bottom0A0 A0A1 A1top0"/>
    </vehicle>
    <vehicle id="729" depart="1215.00">
        <route edges="right0B0 B0B1 B1right1"/>
    </vehicle>
    <vehicle id="730" depart="1216.67">
        <route edges="right1B1 B1B0 B0right0"/>
    </vehicle>
    <vehicle id="731" depart="1218.33">
        <route edges="top1B1 B1A1 A1left1"/>
    </vehicle>
    <vehicle id="732" depart="1220.00">
        <route edges="bottom0A0 A0B0 B0bottom1"/>
    </vehicle>
    <vehicle id="733" depart="1221.67">
        <route edges="right0B0 B0A0 A0left0"/>
    </vehicle>
    <vehicle id="734" depart="1223.33">
        <route edges="bottom0A0 A0B0 B0right0"/>
    </vehicle>
    <vehicle id="735" depart="1225.00">
        <route edges="top0A1 A1A0 A0bottom0"/>
    </vehicle>
    <vehicle id="736" depart="1226.67">
        <route edges="bottom0A0 A0B0 B0bottom1"/>
    </vehicle>
    <vehicle id="737" depart="1228.33">
        <route edges="left0A0 A0bottom0"/>
    </vehicle>
    <vehicle id="738" depart="1230.00">
        <route edges="bottom0A0 A0left0"/>
    </vehicle>
    <vehicle id="739" depart="1231.67">
        <route edges="bottom1B0 B0B1 B1A1 A1left1"/>
    </vehicle>
    <vehicle id="740" depart="1233.33">
        <route edges="right0B0 B0A0 A0A1 A1left1"/>
    </vehicle>
    <vehicle id="741" depart="1235.00">
        <route edges="bottom1B0 B0A0 A0left0"/>
    </vehicle>
    <vehicle id="742" depart="1236.67">
        <route edges="top1B1 B1B0 B0A0 A0left0"/>
    </vehicle>
    <vehicle id="743" depart="1238.33">
        <route edges="right0B0 B0A0 A0A1 A1top0"/>
    </vehicle>
    <vehicle id="744" depart="1240.00">
        <route edges="left0A0 A0A1 A1top0"/>
    </vehicle>
    <vehicle id="745" depart="1241.67">
        <route edges="bottom0A0 A0left0"/>
    </vehicle>
    <vehicle id="746" depart="1243.33">
        <route edges="bottom1B0 B0A0 A0left0"/>
    </vehicle>
    <vehicle id="747" depart="1245.00">
        <route edges="top1B1 B1B0 B0A0 A0bottom0"/>
    </vehicle>
    <vehicle id="748" depart="1246.67">
        <route edges="top0A1 A1B1 B1top1"/>
    </vehicle>
    <vehicle id="749" depart="1248.33">
        <route edges="bottom1B0 B0B1 B1right1"/>
    </vehicle>
    <vehicle id="750" depart="1250.00">
        <route edges="bottom1B0 B0A0 A0bottom0"/>
    </vehicle>
    <vehicle id="751" depart="1251.67">
        <route edges="left0A0 A0A1 A1left1"/>
    </vehicle>
    <vehicle id="752" depart="1253.33">
        <route edges="right0B0 B0A0 A0A1 A1top0"/>
    </vehicle>
    <vehicle id="753" depart="1255.00">
        <route edges="top0A1 A1A0 A0B0 B0right0"/>
    </vehicle>
    <vehicle id="754" depart="1256.67">
        <route edges="bottom0A0 A0left0"/>
    </vehicle>
    <vehicle id="755" depart="1258.33">
        <route edges="right1B1 B1A1 A1A0 A0bottom0"/>
    </vehicle>
    <vehicle id="756" depart="1260.00">
        <route edges="top1B1 B1right1"/>
    </vehicle>
    <vehicle id="757" depart="1261.67">
        <route edges="bottom1B0 B0B1 B1A1 A1left1"/>
    </vehicle>
    <vehicle id="758" depart="1263.33">
        <route edges="left0A0 A0A1 A1top0"/>
    </vehicle>
    <vehicle id="759" depart="1265.00">
        <route edges="bottom1B0 B0A0 A0bottom0"/>
    </vehicle>
    <vehicle id="760" depart="1266.67">
        <route edges="left0A0 A0A1 A1top0"/>
    </vehicle>
    <vehicle id="761" depart="1268.33">
        <route edges="top0A1 A1A0 A0B0 B0right0"/>
    </vehicle>
    <vehicle id="762" depart="1270.00">
        <route edges="right0B0 B0B1 B1right1"/>
    </vehicle>
    <vehicle id="763" depart="1271.67">
        <route edges="left1A1 A1top0"/>
    </vehicle>
    <vehicle id="764" depart="1273.33">
        <route edges="bottom1B0 B0B1 B1right1"/>
    </vehicle>
    <vehicle id="765" depart="1275.00">
        <route edges="right0B0 B0A0 A0bottom0"/>
    </vehicle>
    <vehicle id="766" depart="1276.67">
        <route edges="bottom0A0 A0A1 A1B1 B1right1"/>
    </vehicle>
    <vehicle id="767" depart="1278.33">
        <route edges="top1B1 B1B0 B0bottom1"/>
    </vehicle>
    <vehicle id="768" depart="1280.00">
        <route edges="top0A1 A1left1"/>
    </vehicle>
    <vehicle id="769" depart="1281.67">
        <route edges="left1A1 A1top0"/>
    </vehicle>
    <vehicle id="770" depart="1283.33">
        <route edges="bottom0A0 A0left0"/>
    </vehicle>
    <vehicle id="771" depart="1285.00">
        <route edges="top0A1 A1A0 A0B0 B0right0"/>
    </vehicle>
    <vehicle id="772" depart="1286.67">
        <route edges="bottom1B0 B0A0 A0A1 A1top0"/>
    </vehicle>
    <vehicle id="773" depart="1288.33">
        <route edges="right1B1 B1B0 B0A0 A0left0"/>
    </vehicle>
    <vehicle id="774" depart="1290.00">
        <route edges="bottom0A0 A0B0 B0bottom1"/>
    </vehicle>
    <vehicle id="775" depart="1291.67">
        <route edges="bottom1B0 B0right0"/>
    </vehicle>
    <vehicle id="776" depart="1293.33">
        <route edges="bottom1B0 B0B1 B1right1"/>
    </vehicle>
    <vehicle id="777" depart="1295.00">
        <route edges="left0A0 A0A1 A1top0"/>
    </vehicle>
    <vehicle id="778" depart="1296.67">
        <route edges="right0B0 B0B1 B1top1"/>
    </vehicle>
    <vehicle id="779" depart="1298.33">
        <route edges="top1B1 B1right1"/>
    </vehicle>
    <vehicle id="780" depart="1300.00">
        <route edges="right1B1 B1A1 A1A0 A0bottom0"/>
    </vehicle>
    <vehicle id="781" depart="1301.67">
        <route edges="top1B1 B1B0 B0right0"/>
    </vehicle>
    <vehicle id="782" depart="1303.33">
        <route edges="bottom1B0 B0B1 B1A1 A1left1"/>
    </vehicle>
    <vehicle id="783" depart="1305.00">
        <route edges="top1B1 B1B0 B0bottom1"/>
    </vehicle>
    <vehicle id="784" depart="1306.67">
        <route edges="top0A1 A1B1 B1right1"/>
    </vehicle>
    <vehicle id="785" depart="1308.33">
        <route edges="top0A1 A1A0 A0B0 B0right0"/>
    </vehicle>
    <vehicle id="786" depart="1310.00">
        <route edges="right1B1 B1A1 A1left1"/>
    </vehicle>
    <vehicle id="787" depart="1311.67">
        <route edges="bottom0A0 A0A1 A1B1 B1top1"/>
    </vehicle>
    <vehicle id="788" depart="1313.33">
        <route edges="bottom0A0 A0A1 A1left1"/>
    </vehicle>
    <vehicle id="789" depart="1315.00">
        <route edges="right0B0 B0B1 B1top1"/>
    </vehicle>
    <vehicle id="790" depart="1316.67">
        <route edges="bottom1B0 B0A0 A0left0"/>
    </vehicle>
    <vehicle id="791" depart="1318.33">
        <route edges="top0A1 A1left1"/>
    </vehicle>
    <vehicle id="792" depart="1320.00">
        <route edges="bottom0A0 A0A1 A1B1 B1top1"/>
    </vehicle>
    <vehicle id="793" depart="1321.67">
        <route edges="right1B1 B1A1 A1A0 A0bottom0"/>
    </vehicle>
    <vehicle id="794" depart="1323.33">
        <route edges="bottom0A0 A0left0"/>
    </vehicle>
    <vehicle id="795" depart="1325.00">
        <route edges="left0A0 A0B0 B0B1 B1top1"/>
    </vehicle>
    <vehicle id="796" depart="1326.67">
        <route edges="bottom1B0 B0A0 A0left0"/>
    </vehicle>
    <vehicle id="797" depart="1328.33">
        <route edges="left0A0 A0B0 B0bottom1"/>
    </vehicle>
    <vehicle id="798" depart="1330.00">
        <route edges="top1B1 B1B0 B0bottom1"/>
    </vehicle>
    <vehicle id="799" depart="1331.67">
        <route edges="top1B1 B1B0 B0bottom1"/>
    </vehicle>
    <vehicle id="800" depart="1333.33">
        <route edges="left1A1 A1B1 B1right1"/>
    </vehicle>
    <vehicle id="801" depart="1335.00">
        <route edges="right0B0 B0A0 A0A1 A1top0"/>
    </vehicle>
    <vehicle id="802" depart="1336.67">
        <route edges="right0B0 B0A0 A0A1 A1left1"/>
    </vehicle>
    <vehicle id="803" depart="1338.33">
        <route edges="left1A1 A1A0 A0bottom0"/>
    </vehicle>
    <vehicle id="804" depart="1340.00">
        <route edges="bottom1B0 B0B1 B1right1"/>
    </vehicle>
    <vehicle id="805" depart="1341.67">
        <route edges="bottom1B0 B0A0 A0left0"/>
    </vehicle>
    <vehicle id="806" depart="1343.33">
        <route edges="bottom1B0 B0B1 B1A1 A1left1"/>
    </vehicle>
    <vehicle id="807" depart="1345.00">
        <route edges="bottom0A0 A0A1 A1left1"/>
    </vehicle>
    <vehicle id="808" depart="1346.67">
        <route edges="top0A1 A1A0 A0bottom0"/>
    </vehicle>
    <vehicle id="809" depart="1348.33">
        <route edges="right1B1 B1B0 B0A0 A0left0"/>
    </vehicle>
    <vehicle id="810" depart="1350.00">
        <route edges="left0A0 A0B0 B0bottom1"/>
    </vehicle>
    <vehicle id="811" depart="1351.67">
        <route edges="top0A1 A1A0 A0B0 B0right0"/>
    </vehicle>
    <vehicle id="812" depart="1353.33">
        <route edges="top1B1 B1B0 B0A0 A0bottom0"/>
    </vehicle>
    <vehicle id="813" depart="1355.00">
        <route edges="left0A0 A0A1 A1top0"/>
    </vehicle>
    <vehicle id="814" depart="1356.67">
        <route edges="left0A0 A0B0 B0bottom1"/>
    </vehicle>
    <vehicle id="815" depart="1358.33">
        <route edges="bottom1B0 B0A0 A0bottom0"/>
    </vehicle>
    <vehicle id="816" depart="1360.00">
        <route edges="left0A0 A0B0 B0right0"/>
    </vehicle>
    <vehicle id="817" depart="1361.67">
        <route edges="right0B0 B0B1 B1top1"/>
    </vehicle>
    <vehicle id="818" depart="1363.33">
        <route edges="right0B0 B0B1 B1top1"/>
    </vehicle>
    <vehicle id="819" depart="1365.00">
        <route edges="right0B0 B0A0 A0A1 A1top0"/>
    </vehicle>
    <vehicle id="820" depart="1366.67">
        <route edges="left1A1 A1A0 A0bottom0"/>
    </vehicle>
    <vehicle id="821" depart="1368.33">
        <route edges="bottom0A0 A0B0 B0right0"/>
    </vehicle>
    <vehicle id="822" depart="1370.00">
        <route edges="top0A1 A1A0 A0bottom0"/>
    </vehicle>
    <vehicle id="823" depart="1371.67">
        <route edges="bottom1B0 B0B1 B1A1 A1left1"/>
    </vehicle>
    <vehicle id="824" depart="1373.33">
        <route edges="left0A0 A0A1 A1B1 B1right1"/>
    </vehicle>
    <vehicle id="825" depart="1375.00">
        <route edges="left0A0 A0A1 A1left1"/>
    </vehicle>
    <vehicle id="826" depart="1376.67">
        <route edges="left1A1 A1B1 B1top1"/>
    </vehicle>
    <vehicle id="827" depart="1378.33">
        <route edges="left0A0 A0B0 B0right0"/>
    </vehicle>
    <vehicle id="828" depart="1380.00">
        <route edges="bottom0A0 A0A1 A1top0"/>
    </vehicle>
    <vehicle id="829" depart="1381.67">
        <route edges="top1B1 B1B0 B0A0 A0left0"/>
    </vehicle>
    <vehicle id="830" depart="1383.33">
        <route edges="left0A0 A0B0 B0right0"/>
    </vehicle>
    <vehicle id="831" depart="1385.00">
        <route edges="right0B0 B0bottom1"/>
    </vehicle>
    <vehicle id="832" depart="1386.67">
        <route edges="left0A0 A0A1 A1left1"/>
    </vehicle>
    <vehicle id="833" depart="1388.33">
        <route edges="left1A1 A1B1 B1B0 B0bottom1"/>
    </vehicle>
    <vehicle id="834" depart="1390.00">
        <route edges="right0B0 B0B1 B1right1"/>
    </vehicle>
    <vehicle id="835" depart="1391.67">
        <route edges="left1A1 A1top0"/>
    </vehicle>
    <vehicle id="836" depart="1393.33">
        <route edges="top0A1 A1B1 B1top1"/>
    </vehicle>
    <vehicle id="837" depart="1395.00">
        <route edges="bottom1B0 B0right0"/>
    </vehicle>
    <vehicle id="838" depart="1396.67">
        <route edges="bottom1B0 B0right0"/>
    </vehicle>
    <vehicle id="839" depart="1398.33">
        <route edges="bottom0A0 A0B0 B0bottom1"/>
    </vehicle>
    <vehicle id="840" depart="1400.00">
        <route edges="top1B1 B1right1"/>
    </vehicle>
    <vehicle id="841" depart="1401.67">
        <route edges="right0B0 B0A0 A0A1 A1top0"/>
    </vehicle>
    <vehicle id="842" depart="1403.33">
        <route edges="bottom0A0 A0B0 B0bottom1"/>
    </vehicle>
    <vehicle id="843" depart="1405.00">
        <route edges="bottom0A0 A0B0 B0right0"/>
    </vehicle>
    <vehicle id="844" depart="1406.67">
        <route edges="right1B1 B1B0 B0right0"/>
    </vehicle>
    <vehicle id="845" depart="1408.33">
        <route edges="left0A0 A0bottom0"/>
    </vehicle>
    <vehicle id="846" depart="1410.00">
        <route edges="top0A1 A1left1"/>
    </vehicle>
    <vehicle id="847" depart="1411.67">
        <route edges="bottom1B0 B0A0 A0A1 A1top0"/>
    </vehicle>
    <vehicle id="848" depart="1413.33">
        <route edges="top0A1 A1B1 B1top1"/>
    </vehicle>
    <vehicle id="849" depart="1415.00">
        <route edges="right0B0 B0B1 B1top1"/>
    </vehicle>
    <vehicle id="850" depart="1416.67">
        <route edges="bottom1B0 B0A0 A0A1 A1top0"/>
    </vehicle>
    <vehicle id="851" depart="1418.33">
        <route edges="bottom0A0 A0left0"/>
    </vehicle>
    <vehicle id="852" depart="1420.00">
        <route edges="top1B1 B1B0 B0A0 A0bottom0"/>
    </vehicle>
    <vehicle id="853" depart="1421.67">
        <route edges="right1B1 B1B0 B0bottom1"/>
    </vehicle>
    <vehicle id="854" depart="1423.33">
        <route edges="bottom0A0 A0A1 A1left1"/>
    </vehicle>
    <vehicle id="855" depart="1425.00">
        <route edges="top1B1 B1A1 A1left1"/>
    </vehicle>
    <vehicle id="856" depart="1426.67">
        <route edges="bottom1B0 B0B1 B1top1"/>
    </vehicle>
    <vehicle id="857" depart="1428.33">
        <route edges="right0B0 B0A0 A0A1 A1left1"/>
    </vehicle>
    <vehicle id="858" depart="1430.00">
        <route edges="right0B0 B0A0 A0A1 A1top0"/>
    </vehicle>
    <vehicle id="859" depart="1431.67">
        <route edges="left1A1 A1B1 B1B0 B0bottom1"/>
    </vehicle>
    <vehicle id="860" depart="1433.33">
        <route edges="top1B1 B1B0 B0bottom1"/>
    </vehicle>
    <vehicle id="861" depart="1435.00">
        <route edges="top0A1 A1left1"/>
    </vehicle>
    <vehicle id="862" depart="1436.67">
        <route edges="bottom1B0 B0A0 A0bottom0"/>
    </vehicle>
    <vehicle id="863" depart="1438.33">
        <route edges="top1B1 B1B0 B0A0 A0bottom0"/>
    </vehicle>
    <vehicle id="864" depart="1440.00">
        <route edges="left1A1 A1B1 B1B0 B0right0"/>
    </vehicle>
    <vehicle id="865" depart="1441.67">
        <route edges="right1B1 B1B0 B0bottom1"/>
    </vehicle>
    <vehicle id="866" depart="1443.33">
        <route edges="left1A1 A1B1 B1right1"/>
    </vehicle>
    <vehicle id="867" depart="1445.00">
        <route edges="left1A1 A1B1 B1right1"/>
    </vehicle>
    <vehicle id="868" depart="1446.67">
        <route edges="bottom0A0 A0B0 B0right0"/>
    </vehicle>
    <vehicle id="869" depart="1448.33">
        <route edges="bottom0A0 A0A1 A1top0"/>
    </vehicle>
    <vehicle id="870" depart="1450.00">
        <route edges="left1A1 A1A0 A0left0"/>
    </vehicle>
    <vehicle id="871" depart="1451.67">
        <route edges="left1A1 A1B1 B1right1"/>
    </vehicle>
    <vehicle id="872" depart="1453.33">
        <route edges="bottom0A0 A0left0"/>
    </vehicle>
    <vehicle id="873" depart="1455.00">
        <route edges="top1B1 B1A1 A1top0"/>
    </vehicle>
    <vehicle id="874" depart="1456.67">
        <route edges="left1A1 A1B1 B1top1"/>
    </vehicle>
    <vehicle id="875" depart="1458.33">
        <route edges="top0A1 A1A0 A0left0"/>
    </vehicle>
    <vehicle id="876" depart="1460.00">
        <route edges="right0B0 B0A0 A0left0"/>
    </vehicle>
    <vehicle id="877" depart="1461.67">
        <route edges="top0A1 A1B1 B1B0 B0bottom1"/>
    </vehicle>
    <vehicle id="878" depart="1463.33">
        <route edges="top0A1 A1A0 A0bottom0"/>
    </vehicle>
    <vehicle id="879" depart="1465.00">
        <route edges="top1B1 B1B0 B0A0 A0left0"/>
    </vehicle>
    <vehicle id="880" depart="1466.67">
        <route edges="top1B1 B1B0 B0A0 A0bottom0"/>
    </vehicle>
    <vehicle id="881" depart="1468.33">
        <route edges="bottom0A0 A0A1 A1top0"/>
    </vehicle>
    <vehicle id="882" depart="1470.00">
        <route edges="top1B1 B1A1 A1top0"/>
    </vehicle>
    <vehicle id="883" depart="1471.67">
        <route edges="right0B0 B0A0 A0left0"/>
    </vehicle>
    <vehicle id="884" depart="1473.33">
        <route edges="right0B0 B0A0 A0A1 A1top0"/>
    </vehicle>
    <vehicle id="885" depart="1475.00">
        <route edges="top1B1 B1B0 B0right0"/>
    </vehicle>
    <vehicle id="886" depart="1476.67">
        <route edges="left1A1 A1A0 A0left0"/>
    </vehicle>
    <vehicle id="887" depart="1478.33">
        <route edges="bottom1B0 B0B1 B1top1"/>
    </vehicle>
    <vehicle id="888" depart="1480.00">
        <route edges="right0B0 B0A0 A0left0"/>
    </vehicle>
    <vehicle id="889" depart="1481.67">
        <route edges="top0A1 A1A0 A0left0"/>
    </vehicle>
    <vehicle id="890" depart="1483.33">
        <route edges="left1A1 A1B1 B1top1"/>
    </vehicle>
    <vehicle id="891" depart="1485.00">
        <route edges="bottom0A0 A0left0"/>
    </vehicle>
    <vehicle id="892" depart="1486.67">
        <route edges="left0A0 A0A1 A1left1"/>
    </vehicle>
    <vehicle id="893" depart="1488.33">
        <route edges="left0A0 A0bottom0"/>
    </vehicle>
    <vehicle id="894" depart="1490.00">
        <route edges="left1A1 A1top0"/>
    </vehicle>
    <vehicle id="895" depart="1491.67">
        <route edges="right1B1 B1A1 A1left1"/>
    </vehicle>
    <vehicle id="896" depart="1493.33">
        <route edges="right0B0 B0A0 A0A1 A1left1"/>
    </vehicle>
    <vehicle id="897" depart="1495.00">
        <route edges="top0A1 A1A0 A0left0"/>
    </vehicle>
    <vehicle id="898" depart="1496.67">
        <route edges="left1A1 A1top0"/>
    </vehicle>
    <vehicle id="899" depart="1498.33">
        <route edges="left1A1 A1B1 B1B0 B0bottom1"/>
    </vehicle>
    <vehicle id="900" depart="1500.00">
        <route edges="right0B0 B0A0 A0A1 A1left1"/>
    </vehicle>
    <vehicle id="901" depart="1501.67">
        <route edges="top0A1 A1B1 B1top1"/>
    </vehicle>
    <vehicle id="902" depart="1503.33">
        <route edges="right1B1 B1A1 A1left1"/>
    </vehicle>
    <vehicle id="903" depart="1505.00">
        <route edges="right0B0 B0A0 A0A1 A1top0"/>
    </vehicle>
    <vehicle id="904" depart="1506.67">
        <route edges="left1A1 A1top0"/>
    </vehicle>
    <vehicle id="905" depart="1508.33">
        <route edges="right0B0 B0A0 A0left0"/>
    </vehicle>
    <vehicle id="906" depart="1510.00">
        <route edges="bottom1B0 B0A0 A0left0"/>
    </vehicle>
    <vehicle id="907" depart="1511.67">
        <route edges="right0B0 B0A0 A0left0"/>
    </vehicle>
    <vehicle id="908" depart="1513.33">
        <route edges="top0A1 A1B1 B1top1"/>
    </vehicle>
    <vehicle id="909" depart="1515.00">
        <route edges="top0A1 A1left1"/>
    </vehicle>
    <vehicle id="910" depart="1516.67">
        <route edges="top1B1 B1A1 A1left1"/>
    </vehicle>
    <vehicle id="911" depart="1518.33">
        <route edges="left0A0 A0B0 B0bottom1"/>
    </vehicle>
    <vehicle id="912" depart="1520.00">
        <route edges="right1B1 B1A1 A1top0"/>
    </vehicle>
    <vehicle id="913" depart="1521.67">
        <route edges="top0A1 A1B1 B1right1"/>
    </vehicle>
    <vehicle id="914" depart="1523.33">
        <route edges="left1A1 A1B1 B1B0 B0right0"/>
    </vehicle>
    <vehicle id="915" depart="1525.00">
        <route edges="right1B1 B1B0 B0A0 A0left0"/>
    </vehicle>
    <vehicle id="916" depart="1526.67">
        <route edges="left1A1 A1B1 B1top1"/>
    </vehicle>
    <vehicle id="917" depart="1528.33">
        <route edges="top1B1 B1B0 B0bottom1"/>
    </vehicle>
    <vehicle id="918" depart="1530.00">
        <route edges="top0A1 A1B1 B1right1"/>
    </vehicle>
    <vehicle id="919" depart="1531.67">
        <route edges="bottom1B0 B0A0 A0bottom0"/>
    </vehicle>
    <vehicle id="920" depart="1533.33">
        <route edges="right0B0 B0A0 A0A1 A1top0"/>
    </vehicle>
    <vehicle id="921" depart="1535.00">
        <route edges="right1B1 B1A1 A1left1"/>
    </vehicle>
    <vehicle id="922" depart="1536.67">
        <route edges="left1A1 A1B1 B1right1"/>
    </vehicle>
    <vehicle id="923" depart="1538.33">
        <route edges="bottom0A0 A0A1 A1top0"/>
    </vehicle>
    <vehicle id="924" depart="1540.00">
        <route edges="right1B1 B1top1"/>
    </vehicle>
    <vehicle id="925" depart="1541.67">
        <route edges="top0A1 A1A0 A0left0"/>
    </vehicle>
    <vehicle id="926" depart="1543.33">
        <route edges="left1A1 A1B1 B1B0 B0bottom1"/>
    </vehicle>
    <vehicle id="927" depart="1545.00">
        <route edges="right1B1 B1B0 B0right0"/>
    </vehicle>
    <vehicle id="928" depart="1546.67">
        <route edges="bottom1B0 B0A0 A0left0"/>
    </vehicle>
    <vehicle id="929" depart="1548.33">
        <route edges="top1B1 B1B0 B0A0 A0left0"/>
    </vehicle>
    <vehicle id="930" depart="1550.00">
        <route edges="top1B1 B1B0 B0A0 A0bottom0"/>
    </vehicle>
    <vehicle id="931" depart="1551.67">
        <route edges="right0B0 B0A0 A0left0"/>
    </vehicle>
    <vehicle id="932" depart="1553.33">
        <route edges="bottom1B0 B0B1 B1A1 A1left1"/>
    </vehicle>
    <vehicle id="933" depart="1555.00">
        <route edges="top0A1 A1A0 A0B0 B0right0"/>
    </vehicle>
    <vehicle id="934" depart="1556.67">
        <route edges="bottom1B0 B0A0 A0A1 A1top0"/>
    </vehicle>
    <vehicle id="935" depart="1558.33">
        <route edges="left1A1 A1B1 B1top1"/>
    </vehicle>
    <vehicle id="936" depart="1560.00">
        <route edges="bottom0A0 A0B0 B0bottom1"/>
    </vehicle>
    <vehicle id="937" depart="1561.67">
        <route edges="right0B0 B0A0 A0left0"/>
    </vehicle>
    <vehicle id="938" depart="1563.33">
        <route edges="top1B1 B1A1 A1left1"/>
    </vehicle>
    <vehicle id="939" depart="1565.00">
        <route edges="bottom0A0 A0A1 A1top0"/>
    </vehicle>
    <vehicle id="940" depart="1566.67">
        <route edges="right0B0 B0B1 B1top1"/>
    </vehicle>
    <vehicle id="941" depart="1568.33">
        <route edges="right1B1 B1B0 B0A0 A0left0"/>
    </vehicle>
    <vehicle id="942" depart="1570.00">
        <route edges="top1B1 B1B0 B0A0 A0bottom0"/>
    </vehicle>
    <vehicle id="943" depart="1571.67">
        <route edges="right1B1 B1A1 A1A0 A0bottom0"/>
    </vehicle>
    <vehicle id="944" depart="1573.33">
        <route edges="top0A1 A1A0 A0left0"/>
    </vehicle>
    <vehicle id="945" depart="1575.00">
        <route edges="top0A1 A1B1 B1right1"/>
    </vehicle>
    <vehicle id="946" depart="1576.67">
        <route edges="top0A1 A1A0 A0bottom0"/>
    </vehicle>
    <vehicle id="947" depart="1578.33">
        <route edges="left1A1 A1A0 A0bottom0"/>
    </vehicle>
    <vehicle id="948" depart="1580.00">
        <route edges="right1B1 B1top1"/>
    </vehicle>
    <vehicle id="949" depart="1581.67">
        <route edges="right1B1 B1B0 B0A0 A0left0"/>
    </vehicle>
    <vehicle id="950" depart="1583.33">
        <route edges="left0A0 A0A1 A1left1"/>
    </vehicle>
    <vehicle id="951" depart="1585.00">
        <route edges="left0A0 A0B0 B0bottom1"/>
    </vehicle>
    <vehicle id="952" depart="1586.67">
        <route edges="bottom1B0 B0A0 A0bottom0"/>
    </vehicle>
    <vehicle id="953" depart="1588.33">
        <route edges="bottom1B0 B0A0 A0bottom0"/>
    </vehicle>
    <vehicle id="954" depart="1590.00">
        <route edges="right1B1 B1A1 A1top0"/>
    </vehicle>
    <vehicle id="955" depart="1591.67">
        <route edges="right0B0 B0bottom1"/>
    </vehicle>
    <vehicle id="956" depart="1593.33">
        <route edges="bottom0A0 A0A1 A1B1 B1right1"/>
    </vehicle>
    <vehicle id="957" depart="1595.00">
        <route edges="top0A1 A1A0 A0bottom0"/>
    </vehicle>
    <vehicle id="958" depart="1596.67">
        <route edges="left1A1 A1B1 B1right1"/>
    </vehicle>
    <vehicle id="959" depart="1598.33">
        <route edges="left1A1 A1B1 B1right1"/>
    </vehicle>
    <vehicle id="960" depart="1600.00">
        <route edges="right1B1 B1B0 B0right0"/>
    </vehicle>
    <vehicle id="961" depart="1601.67">
        <route edges="top1B1 B1right1"/>
    </vehicle>
    <vehicle id="962" depart="1603.33">
        <route edges="right0B0 B0A0 A0bottom0"/>
    </vehicle>
    <vehicle id="963" depart="1605.00">
        <route edges="left1A1 A1B1 B1B0 B0right0"/>
    </vehicle>
    <vehicle id="964" depart="1606.67">
        <route edges="right0B0 B0bottom1"/>
    </vehicle>
    <vehicle id="965" depart="1608.33">
        <route edges="left0A0 A0A1 A1B1 B1right1"/>
    </vehicle>
    <vehicle id="966" depart="1610.00">
        <route edges="bottom1B0 B0right0"/>
    </vehicle>
    <vehicle id="967" depart="1611.67">
        <route edges="left1A1 A1A0 A0left0"/>
    </vehicle>
    <vehicle id="968" depart="1613.33">
        <route edges="bottom0A0 A0left0"/>
    </vehicle>
    <vehicle id="969" depart="1615.00">
        <route edges="left0A0 A0A1 A1top0"/>
    </vehicle>
    <vehicle id="970" depart="1616.67">
        <route edges="top0A1 A1B1 B1top1"/>
    </vehicle>
    <vehicle id="971" depart="1618.33">
        <route edges="left1A1 A1top0"/>
    </vehicle>
    <vehicle id="972" depart="1620.00">
        <route edges="right0B0 B0A0 A0bottom0"/>
    </vehicle>
    <vehicle id="973" depart="1621.67">
        <route edges="top1B1 B1B0 B0right0"/>
    </vehicle>
    <vehicle id="974" depart="1623.33">
        <route edges="right0B0 B0A0 A0A1 A1top0"/>
    </vehicle>
    <vehicle id="975" depart="1625.00">
        <route edges="top1B1 B1B0 B0bottom1"/>
    </vehicle>
    <vehicle id="976" depart="1626.67">
        <route edges="left1A1 A1B1 B1B0 B0right0"/>
    </vehicle>
    <vehicle id="977" depart="1628.33">
        <route edges="left1A1 A1A0 A0bottom0"/>
    </vehicle>
    <vehicle id="978" depart="1630.00">
        <route edges="right0B0 B0B1 B1right1"/>
    </vehicle>
    <vehicle id="979" depart="1631.67">
        <route edges="left0A0 A0bottom0"/>
    </vehicle>
    <vehicle id="980" depart="1633.33">
        <route edges="bottom0A0 A0A1 A1B1 B1top1"/>
    </vehicle>
    <vehicle id="981" depart="1635.00">
        <route edges="bottom0A0 A0B0 B0right0"/>
    </vehicle>
    <vehicle id="982" depart="1636.67">
        <route edges="bottom0A0 A0B0 B0bottom1"/>
    </vehicle>
    <vehicle id="983" depart="1638.33">
        <route edges="top1B1 B1B0 B0A0 A0left0"/>
    </vehicle>
    <vehicle id="984" depart="1640.00">
        <route edges="left0A0 A0B0 B0bottom1"/>
    </vehicle>
    <vehicle id="985" depart="1641.67">
        <route edges="right0B0 B0bottom1"/>
    </vehicle>
    <vehicle id="986" depart="1643.33">
        <route edges="left1A1 A1A0 A0bottom0"/>
    </vehicle>
    <vehicle id="987" depart="1645.00">
        <route edges="right0B0 B0A0 A0A1 A1left1"/>
    </vehicle>
    <vehicle id="988" depart="1646.67">
        <route edges="right0B0 B0A0 A0A1 A1top0"/>
    </vehicle>
    <vehicle id="989" depart="1648.33">
        <route edges="left0A0 A0B0 B0B1 B1top1"/>
    </vehicle>
    <vehicle id="990" depart="1650.00">
        <route edges="left0A0 A0B0 B0B1 B1top1"/>
    </vehicle>
    <vehicle id="991" depart="1651.67">
        <route edges="left1A1 A1B1 B1B0 B0bottom1"/>
    </vehicle>
    <vehicle id="992" depart="1653.33">
        <route edges="right1B1 B1A1 A1top0"/>
    </vehicle>
    <vehicle id="993" depart="1655.00">
        <route edges="right0B0 B0A0 A0left0"/>
    </vehicle>
    <vehicle id="994" depart="1656.67">
        <route edges="top0A1 A1A0 A0B0 B0right0"/>
    </vehicle>
    <vehicle id="995" depart="1658.33">
        <route edges="left1A1 A1B1 B1B0 B0right0"/>
    </vehicle>
    <vehicle id="996" depart="1660.00">
        <route edges="right0B0 B0A0 A0A1 A1top0"/>
    </vehicle>
    <vehicle id="997" depart="1661.67">
        <route edges="right1B1 B1A1 A1left1"/>
    </vehicle>
    <vehicle id="998" depart="1663.33">
        <route edges="bottom0A0 A0left0"/>
    </vehicle>
    <vehicle id="999" depart="1665.00">
        <route edges="top0A1 A1left1"/>
    </vehicle>
    <vehicle id="1000" depart="1666.67">
        <route edges="top0A1 A1B1 B1right1"/>
    </vehicle>
    <vehicle id="1001" depart="1668.33">
        <route edges="right0B0 B0A0 A0A1 A1left1"/>
    </vehicle>
    <vehicle id="1002" depart="1670.00">
        <route edges="bottom0A0 A0A1 A1B1 B1top1"/>
    </vehicle>
    <vehicle id="1003" depart="1671.67">
        <route edges="top1B1 B1right1"/>
    </vehicle>
    <vehicle id="1004" depart="1673.33">
        <route edges="left1A1 A1B1 B1B0 B0right0"/>
    </vehicle>
    <vehicle id="1005" depart="1675.00">
        <route edges="top1B1 B1B0 B0bottom1"/>
    </vehicle>
    <vehicle id="1006" depart="1676.67">
        <route edges="bottom1B0 B0B1 B1top1"/>
    </vehicle>
    <vehicle id="1007" depart="1678.33">
        <route edges="right0B0 B0B1 B1right1"/>
    </vehicle>
    <vehicle id="1008" depart="1680.00">
        <route edges="right0B0 B0A0 A0bottom0"/>
    </vehicle>
    <vehicle id="1009" depart="1681.67">
        <route edges="left1A1 A1A0 A0bottom0"/>
    </vehicle>
    <vehicle id="1010" depart="1683.33">
        <route edges="left0A0 A0B0 B0B1 B1top1"/>
    </vehicle>
    <vehicle id="1011" depart="1685.00">
        <route edges="right1B1 B1B0 B0bottom1"/>
    </vehicle>
    <vehicle id="1012" depart="1686.67">
        <route edges="bottom0A0 A0B0 B0right0"/>
    </vehicle>
    <vehicle id="1013" depart="1688.33">
        <route edges="right1B1 B1top1"/>
    </vehicle>
    <vehicle id="1014" depart="1690.00">
        <route edges="left1A1 A1B1 B1B0 B0bottom1"/>
    </vehicle>
    <vehicle id="1015" depart="1691.67">
        <route edges="right0B0 B0bottom1"/>
    </vehicle>
    <vehicle id="1016" depart="1693.33">
        <route edges="right1B1 B1B0 B0A0 A0left0"/>
    </vehicle>
    <vehicle id="1017" depart="1695.00">
        <route edges="bottom0A0 A0B0 B0bottom1"/>
    </vehicle>
    <vehicle id="1018" depart="1696.67">
        <route edges="left0A0 A0A1 A1B1 B1right1"/>
    </vehicle>
    <vehicle id="1019" depart="1698.33">
        <route edges="bottom1B0 B0A0 A0left0"/>
    </vehicle>
    <vehicle id="1020" depart="1700.00">
        <route edges="top0A1 A1A0 A0bottom0"/>
    </vehicle>
    <vehicle id="1021" depart="1701.67">
        <route edges="left0A0 A0B0 B0right0"/>
    </vehicle>
    <vehicle id="1022" depart="1703.33">
        <route edges="right0B0 B0A0 A0A1 A1left1"/>
    </vehicle>
    <vehicle id="1023" depart="1705.00">
        <route edges="bottom1B0 B0B1 B1right1"/>
    </vehicle>
    <vehicle id="1024" depart="1706.67">
        <route edges="left0A0 A0B0 B0B1 B1top1"/>
    </vehicle>
    <vehicle id="1025" depart="1708.33">
        <route edges="bottom0A0 A0B0 B0bottom1"/>
    </vehicle>
    <vehicle id="1026" depart="1710.00">
        <route edges="left0A0 A0A1 A1top0"/>
    </vehicle>
    <vehicle id="1027" depart="1711.67">
        <route edges="left1A1 A1B1 B1right1"/>
    </vehicle>
    <vehicle id="1028" depart="1713.33">
        <route edges="bottom1B0 B0B1 B1right1"/>
    </vehicle>
    <vehicle id="1029" depart="1715.00">
        <route edges="bottom0A0 A0B0 B0right0"/>
    </vehicle>
    <vehicle id="1030" depart="1716.67">
        <route edges="top0A1 A1left1"/>
    </vehicle>
    <vehicle id="1031" depart="1718.33">
        <route edges="left0A0 A0B0 B0B1 B1top1"/>
    </vehicle>
    <vehicle id="1032" depart="1720.00">
        <route edges="top1B1 B1right1"/>
    </vehicle>
    <vehicle id="1033" depart="1721.67">
        <route edges="bottom1B0 B0B1 B1top1"/>
    </vehicle>
    <vehicle id="1034" depart="1723.33">
        <route edges="left0A0 A0A1 A1B1 B1right1"/>
    </vehicle>
    <vehicle id="1035" depart="1725.00">
        <route edges="left0A0 A0B0 B0right0"/>
    </vehicle>
    <vehicle id="1036" depart="1726.67">
        <route edges="top1B1 B1B0 B0bottom1"/>
    </vehicle>
    <vehicle id="1037" depart="1728.33">
        <route edges="bottom0A0 A0B0 B0right0"/>
    </vehicle>
    <vehicle id="1038" depart="1730.00">
        <route edges="top1B1 B1right1"/>
    </vehicle>
    <vehicle id="1039" depart="1731.67">
        <route edges="bottom0A0 A0A1 A1left1"/>
    </vehicle>
    <vehicle id="1040" depart="1733.33">
        <route edges="top0A1 A1A0 A0B0 B0right0"/>
    </vehicle>
    <vehicle id="1041" depart="1735.00">
        <route edges="top0A1 A1A0 A0B0 B0right0"/>
    </vehicle>
    <vehicle id="1042" depart="1736.67">
        <route edges="left1A1 A1A0 A0bottom0"/>
    </vehicle>
    <vehicle id="1043" depart="1738.33">
        <route edges="top0A1 A1A0 A0left0"/>
    </vehicle>
    <vehicle id="1044" depart="1740.00">
        <route edges="top0A1 A1A0 A0B0 B0right0"/>
    </vehicle>
    <vehicle id="1045" depart="1741.67">
        <route edges="top1B1 B1B0 B0right0"/>
    </vehicle>
    <vehicle id="1046" depart="1743.33">
        <route edges="left1A1 A1B1 B1B0 B0bottom1"/>
    </vehicle>
    <vehicle id="1047" depart="1745.00">
        <route edges="bottom0A0 A0left0"/>
    </vehicle>
    <vehicle id="1048" depart="1746.67">
        <route edges="right0B0 B0A0 A0left0"/>
    </vehicle>
    <vehicle id="1049" depart="1748.33">
        <route edges="left0A0 A0B0 B0right0"/>
    </vehicle>
    <vehicle id="1050" depart="1750.00">
        <route edges="right0B0 B0B1 B1top1"/>
    </vehicle>
    <vehicle id="1051" depart="1751.67">
        <route edges="left1A1 A1B1 B1B0 B0bottom1"/>
    </vehicle>
    <vehicle id="1052" depart="1753.33">
        <route edges="left1A1 A1B1 B1right1"/>
    </vehicle>
    <vehicle id="1053" depart="1755.00">
        <route edges="right1B1 B1top1"/>
    </vehicle>
    <vehicle id="1054" depart="1756.67">
        <route edges="bottom1B0 B0A0 A0left0"/>
    </vehicle>
    <vehicle id="1055" depart="1758.33">
        <route edges="left0A0 A0B0 B0bottom1"/>
    </vehicle>
    <vehicle id="1056" depart="1760.00">
        <route edges="right1B1 B1B0 B0A0 A0left0"/>
    </vehicle>
    <vehicle id="1057" depart="1761.67">
        <route edges="left0A0 A0B0 B0bottom1"/>
    </vehicle>
    <vehicle id="1058" depart="1763.33">
        <route edges="left0A0 A0A1 A1B1 B1right1"/>
    </vehicle>
    <vehicle id="1059" depart="1765.00">
        <route edges="bottom0A0 A0A1 A1B1 B1right1"/>
    </vehicle>
    <vehicle id="1060" depart="1766.67">
        <route edges="bottom1B0 B0right0"/>
    </vehicle>
    <vehicle id="1061" depart="1768.33">
        <route edges="top0A1 A1B1 B1top1"/>
    </vehicle>
    <vehicle id="1062" depart="1770.00">
        <route edges="top1B1 B1B0 B0A0 A0bottom0"/>
    </vehicle>
    <vehicle id="1063" depart="1771.67">
        <route edges="right1B1 B1top1"/>
    </vehicle>
    <vehicle id="1064" depart="1773.33">
        <route edges="top0A1 A1left1"/>
    </vehicle>
    <vehicle id="1065" depart="1775.00">
        <route edges="top1B1 B1B0 B0A0 A0bottom0"/>
    </vehicle>
    <vehicle id="1066" depart="1776.67">
        <route edges="right0B0 B0A0 A0left0"/>
    </vehicle>
    <vehicle id="1067" depart="1778.33">
        <route edges="top0A1 A1B1 B1top1"/>
    </vehicle>
    <vehicle id="1068" depart="1780.00">
        <route edges="left1A1 A1B1 B1right1"/>
    </vehicle>
    <vehicle id="1069" depart="1781.67">
        <route edges="bottom1B0 B0A0 A0bottom0"/>
    </vehicle>
    <vehicle id="1070" depart="1783.33">
        <route edges="bottom0A0 A0B0 B0right0"/>
    </vehicle>
    <vehicle id="1071" depart="1785.00">
        <route edges="top1B1 B1B0 B0A0 A0bottom0"/>
    </vehicle>
    <vehicle id="1072" depart="1786.67">
        <route edges="right0B0 B0A0 A0A1 A1left1"/>
    </vehicle>
    <vehicle id="1073" depart="1788.33">
        <route edges="bottom0A0 A0A1 A1left1"/>
    </vehicle>
    <vehicle id="1074" depart="1790.00">
        <route edges="left0A0 A0B0 B0bottom1"/>
    </vehicle>
    <vehicle id="1075" depart="1791.67">
        <route edges="right0B0 B0B1 B1right1"/>
    </vehicle>
    <vehicle id="1076" depart="1793.33">
        <route edges="top0A1 A1A0 A0left0"/>
    </vehicle>
    <vehicle id="1077" depart="1795.00">
        <route edges="right1B1 B1top1"/>
    </vehicle>
    <vehicle id="1078" depart="1796.67">
        <route edges="top1B1 B1B0 B0right0"/>
    </vehicle>
    <vehicle id="1079" depart="1798.33">
        <route edges="right1B1 B1A1 A1left1"/>
    </vehicle>
    <vehicle id="1080" depart="1800.00">
        <route edges="top1B1 B1right1"/>
    </vehicle>
    <vehicle id="1081" depart="1801.67">
        <route edges="left0A0 A0A1 A1left1"/>
    </vehicle>
    <vehicle id="1082" depart="1803.33">
        <route edges="bottom0A0 A0A1 A1top0"/>
    </vehicle>
    <vehicle id="1083" depart="1805.00">
        <route edges="top0A1 A1B1 B1right1"/>
    </vehicle>
    <vehicle id="1084" depart="1806.67">
        <route edges="bottom1B0 B0A0 A0left0"/>
    </vehicle>
    <vehicle id="1085" depart="1808.33">
        <route edges="bottom1B0 B0B1 B1A1 A1left1"/>
    </vehicle>
    <vehicle id="1086" depart="1810.00">
        <route edges="bottom1B0 B0A0 A0left0"/>
    </vehicle>
    <vehicle id="1087" depart="1811.67">
        <route edges="right0B0 B0B1 B1top1"/>
    </vehicle>
    <vehicle id="1088" depart="1813.33">
        <route edges="top0A1 A1B1 B1B0 B0bottom1"/>
    </vehicle>
    <vehicle id="1089" depart="1815.00">
        <route edges="left0A0 A0B0 B0B1 B1top1"/>
    </vehicle>
    <vehicle id="1090" depart="1816.67">
        <route edges="bottom1B0 B0A0 A0bottom0"/>
    </vehicle>
    <vehicle id="1091" depart="1818.33">
        <route edges="bottom1B0 B0B1 B1right1"/>
    </vehicle>
    <vehicle id="1092" depart="1820.00">
        <route edges="right1B1 B1A1 A1left1"/>
    </vehicle>
    <vehicle id="1093" depart="1821.67">
        <route edges="bottom1B0 B0right0"/>
    </vehicle>
    <vehicle id="1094" depart="1823.33">
        <route edges="right0B0 B0B1 B1right1"/>
    </vehicle>
    <vehicle id="1095" depart="1825.00">
        <route edges="left1A1 A1A0 A0bottom0"/>
    </vehicle>
    <vehicle id="1096" depart="1826.67">
        <route edges="bottom0A0 A0left0"/>
    </vehicle>
    <vehicle id="1097" depart="1828.33">
        <route edges="right0B0 B0A0 A0bottom0"/>
    </vehicle>
    <vehicle id="1098" depart="1830.00">
        <route edges="top1B1 B1A1 A1top0"/>
    </vehicle>
    <vehicle id="1099" depart="1831.67">
        <route edges="right0B0 B0A0 A0left0"/>
    </vehicle>
    <vehicle id="1100" depart="1833.33">
        <route edges="bottom1B0 B0A0 A0left0"/>
    </vehicle>
    <vehicle id="1101" depart="1835.00">
        <route edges="right0B0 B0B1 B1top1"/>
    </vehicle>
    <vehicle id="1102" depart="1836.67">
        <route edges="left0A0 A0A1 A1left1"/>
    </vehicle>
    <vehicle id="1103" depart="1838.33">
        <route edges="left0A0 A0bottom0"/>
    </vehicle>
    <vehicle id="1104" depart="1840.00">
        <route edges="bottom0A0 A0A1 A1B1 B1right1"/>
    </vehicle>
    <vehicle id="1105" depart="1841.67">
        <route edges="top1B1 B1B0 B0A0 A0bottom0"/>
    </vehicle>
    <vehicle id="1106" depart="1843.33">
        <route edges="bottom0A0 A0A1 A1top0"/>
    </vehicle>
    <vehicle id="1107" depart="1845.00">
        <route edges="top0A1 A1A0 A0left0"/>
    </vehicle>
    <vehicle id="1108" depart="1846.67">
        <route edges="bottom1B0 B0B1 B1top1"/>
    </vehicle>
    <vehicle id="1109" depart="1848.33">
        <route edges="right1B1 B1A1 A1A0 A0bottom0"/>
    </vehicle>
    <vehicle id="1110" depart="1850.00">
        <route edges="top1B1 B1B0 B0A0 A0bottom0"/>
    </vehicle>
    <vehicle id="1111" depart="1851.67">
        <route edges="bottom1B0 B0A0 A0A1 A1top0"/>
    </vehicle>
    <vehicle id="1112" depart="1853.33">
        <route edges="top0A1 A1B1 B1top1"/>
    </vehicle>
    <vehicle id="1113" depart="1855.00">
        <route edges="bottom0A0 A0left0"/>
    </vehicle>
    <vehicle id="1114" depart="1856.67">
        <route edges="bottom0A0 A0left0"/>
    </vehicle>
    <vehicle id="1115" depart="1858.33">
        <route edges="top1B1 B1B0 B0A0 A0bottom0"/>
    </vehicle>
    <vehicle id="1116" depart="1860.00">
        <route edges="right0B0 B0A0 A0left0"/>
    </vehicle>
    <vehicle id="1117" depart="1861.67">
        <route edges="bottom0A0 A0A1 A1left1"/>
    </vehicle>
    <vehicle id="1118" depart="1863.33">
        <route edges="left0A0 A0B0 B0bottom1"/>
    </vehicle>
    <vehicle id="1119" depart="1865.00">
        <route edges="top0A1 A1B1 B1B0 B0bottom1"/>
    </vehicle>
    <vehicle id="1120" depart="1866.67">
        <route edges="right0B0 B0A0 A0A1 A1left1"/>
    </vehicle>
    <vehicle id="1121" depart="1868.33">
        <route edges="bottom1B0 B0A0 A0A1 A1top0"/>
    </vehicle>
    <vehicle id="1122" depart="1870.00">
        <route edges="left1A1 A1B1 B1top1"/>
    </vehicle>
    <vehicle id="1123" depart="1871.67">
        <route edges="bottom1B0 B0A0 A0bottom0"/>
    </vehicle>
    <vehicle id="1124" depart="1873.33">
        <route edges="bottom0A0 A0A1 A1left1"/>
    </vehicle>
    <vehicle id="1125" depart="1875.00">
        <route edges="bottom1B0 B0A0 A0A1 A1top0"/>
    </vehicle>
    <vehicle id="1126" depart="1876.67">
        <route edges="top1B1 B1B0 B0right0"/>
    </vehicle>
    <vehicle id="1127" depart="1878.33">
        <route edges="right0B0 B0B1 B1right1"/>
    </vehicle>
    <vehicle id="1128" depart="1880.00">
        <route edges="top1B1 B1B0 B0A0 A0bottom0"/>
    </vehicle>
    <vehicle id="1129" depart="1881.67">
        <route edges="right1B1 B1B0 B0A0 A0left0"/>
    </vehicle>
    <vehicle id="1130" depart="1883.33">
        <route edges="left1A1 A1top0"/>
    </vehicle>
    <vehicle id="1131" depart="1885.00">
        <route edges="left0A0 A0bottom0"/>
    </vehicle>
    <vehicle id="1132" depart="1886.67">
        <route edges="bottom1B0 B0right0"/>
    </vehicle>
    <vehicle id="1133" depart="1888.33">
        <route edges="bottom0A0 A0B0 B0bottom1"/>
    </vehicle>
    <vehicle id="1134" depart="1890.00">
        <route edges="right0B0 B0A0 A0left0"/>
    </vehicle>
    <vehicle id="1135" depart="1891.67">
        <route edges="bottom0A0 A0A1 A1top0"/>
    </vehicle>
    <vehicle id="1136" depart="1893.33">
        <route edges="bottom0A0 A0A1 A1B1 B1right1"/>
    </vehicle>
    <vehicle id="1137" depart="1895.00">
        <route edges="top1B1 B1B0 B0A0 A0bottom0"/>
    </vehicle>
    <vehicle id="1138" depart="1896.67">
        <route edges="top0A1 A1B1 B1right1"/>
    </vehicle>
    <vehicle id="1139" depart="1898.33">
        <route edges="bottom0A0 A0B0 B0bottom1"/>
    </vehicle>
    <vehicle id="1140" depart="1900.00">
        <route edges="left1A1 A1A0 A0left0"/>
    </vehicle>
    <vehicle id="1141" depart="1901.67">
        <route edges="top0A1 A1B1 B1B0 B0bottom1"/>
    </vehicle>
    <vehicle id="1142" depart="1903.33">
        <route edges="top0A1 A1B1 B1top1"/>
    </vehicle>
    <vehicle id="1143" depart="1905.00">
        <route edges="top1B1 B1B0 B0right0"/>
    </vehicle>
    <vehicle id="1144" depart="1906.67">
        <route edges="top0A1 A1A0 A0bottom0"/>
    </vehicle>
    <vehicle id="1145" depart="1908.33">
        <route edges="left0A0 A0A1 A1top0"/>
    </vehicle>
    <vehicle id="1146" depart="1910.00">
        <route edges="right0B0 B0A0 A0A1 A1left1"/>
    </vehicle>
    <vehicle id="1147" depart="1911.67">
        <route edges="top0A1 A1B1 B1B0 B0bottom1"/>
    </vehicle>
    <vehicle id="1148" depart="1913.33">
        <route edges="top1B1 B1A1 A1left1"/>
    </vehicle>
    <vehicle id="1149" depart="1915.00">
        <route edges="top1B1 B1B0 B0bottom1"/>
    </vehicle>
    <vehicle id="1150" depart="1916.67">
        <route edges="left1A1 A1B1 B1B0 B0bottom1"/>
    </vehicle>
    <vehicle id="1151" depart="1918.33">
        <route edges="bottom0A0 A0B0 B0right0"/>
    </vehicle>
    <vehicle id="1152" depart="1920.00">
        <route edges="right0B0 B0B1 B1right1"/>
    </vehicle>
    <vehicle id="1153" depart="1921.67">
        <route edges="bottom0A0 A0A1 A1top0"/>
    </vehicle>
    <vehicle id="1154" depart="1923.33">
        <route edges="right0B0 B0A0 A0bottom0"/>
    </vehicle>
    <vehicle id="1155" depart="1925.00">
        <route edges="top0A1 A1B1 B1top1"/>
    </vehicle>
    <vehicle id="1156" depart="1926.67">
        <route edges="top1B1 B1A1 A1top0"/>
    </vehicle>
    <vehicle id="1157" depart="1928.33">
        <route edges="right0B0 B0B1 B1top1"/>
    </vehicle>
    <vehicle id="1158" depart="1930.00">
        <route edges="right1B1 B1A1 A1left1"/>
    </vehicle>
    <vehicle id="1159" depart="1931.67">
        <route edges="right0B0 B0B1 B1right1"/>
    </vehicle>
    <vehicle id="1160" depart="1933.33">
        <route edges="top0A1 A1A0 A0left0"/>
    </vehicle>
    <vehicle id="1161" depart="1935.00">
        <route edges="bottom1B0 B0right0"/>
    </vehicle>
    <vehicle id="1162" depart="1936.67">
        <route edges="right1B1 B1B0 B0right0"/>
    </vehicle>
    <vehicle id="1163" depart="1938.33">
        <route edges="left1A1 A1top0"/>
    </vehicle>
    <vehicle id="1164" depart="1940.00">
        <route edges="top1B1 B1A1 A1left1"/>
    </vehicle>
    <vehicle id="1165" depart="1941.67">
        <route edges="left0A0 A0bottom0"/>
    </vehicle>
    <vehicle id="1166" depart="1943.33">
        <route edges="bottom0A0 A0B0 B0right0"/>
    </vehicle>
    <vehicle id="1167" depart="1945.00">
        <route edges="right1B1 B1B0 B0A0 A0left0"/>
    </vehicle>
    <vehicle id="1168" depart="1946.67">
        <route edges="right1B1 B1B0 B0A0 A0left0"/>
    </vehicle>
    <vehicle id="1169" depart="1948.33">
        <route edges="left0A0 A0B0 B0right0"/>
    </vehicle>
    <vehicle id="1170" depart="1950.00">
        <route edges="right0B0 B0bottom1"/>
    </vehicle>
    <vehicle id="1171" depart="1951.67">
        <route edges="top1B1 B1B0 B0A0 A0bottom0"/>
    </vehicle>
    <vehicle id="1172" depart="1953.33">
        <route edges="left0A0 A0B0 B0bottom1"/>
    </vehicle>
    <vehicle id="1173" depart="1955.00">
        <route edges="bottom0A0 A0A1 A1B1 B1right1"/>
    </vehicle>
    <vehicle id="1174" depart="1956.67">
        <route edges="bottom1B0 B0B1 B1top1"/>
    </vehicle>
    <vehicle id="1175" depart="1958.33">
        <route edges="left0A0 A0A1 A1B1 B1right1"/>
    </vehicle>
    <vehicle id="1176" depart="1960.00">
        <route edges="right1B1 B1A1 A1A0 A0bottom0"/>
    </vehicle>
    <vehicle id="1177" depart="1961.67">
        <route edges="right0B0 B0A0 A0A1 A1top0"/>
    </vehicle>
    <vehicle id="1178" depart="1963.33">
        <route edges="top1B1 B1B0 B0A0 A0left0"/>
    </vehicle>
    <vehicle id="1179" depart="1965.00">
        <route edges="left1A1 A1A0 A0left0"/>
    </vehicle>
    <vehicle id="1180" depart="1966.67">
        <route edges="bottom0A0 A0B0 B0bottom1"/>
    </vehicle>
    <vehicle id="1181" depart="1968.33">
        <route edges="right0B0 B0A0 A0left0"/>
    </vehicle>
    <vehicle id="1182" depart="1970.00">
        <route edges="top0A1 A1A0 A0left0"/>
    </vehicle>
    <vehicle id="1183" depart="1971.67">
        <route edges="top1B1 B1B0 B0right0"/>
    </vehicle>
    <vehicle id="1184" depart="1973.33">
        <route edges="top1B1 B1A1 A1top0"/>
    </vehicle>
    <vehicle id="1185" depart="1975.00">
        <route edges="top0A1 A1B1 B1B0 B0bottom1"/>
    </vehicle>
    <vehicle id="1186" depart="1976.67">
        <route edges="right1B1 B1A1 A1top0"/>
    </vehicle>
    <vehicle id="1187" depart="1978.33">
        <route edges="right0B0 B0A0 A0A1 A1left1"/>
    </vehicle>
    <vehicle id="1188" depart="1980.00">
        <route edges="left0A0 A0B0 B0B1 B1top1"/>
    </vehicle>
    <vehicle id="1189" depart="1981.67">
        <route edges="bottom0A0 A0A1 A1B1 B1right1"/>
    </vehicle>
    <vehicle id="1190" depart="1983.33">
        <route edges="right1B1 B1B0 B0A0 A0left0"/>
    </vehicle>
    <vehicle id="1191" depart="1985.00">
        <route edges="left1A1 A1B1 B1right1"/>
    </vehicle>
    <vehicle id="1192" depart="1986.67">
        <route edges="right0B0 B0bottom1"/>
    </vehicle>
    <vehicle id="1193" depart="1988.33">
        <route edges="right0B0 B0A0 A0left0"/>
    </vehicle>
    <vehicle id="1194" depart="1990.00">
        <route edges="top1B1 B1B0 B0right0"/>
    </vehicle>
    <vehicle id="1195" depart="1991.67">
        <route edges="left0A0 A0A1 A1left1"/>
    </vehicle>
    <vehicle id="1196" depart="1993.33">
        <route edges="right0B0 B0A0 A0A1 A1left1"/>
    </vehicle>
    <vehicle id="1197" depart="1995.00">
        <route edges="left0A0 A0B0 B0bottom1"/>
    </vehicle>
    <vehicle id="1198" depart="1996.67">
        <route edges="top1B1 B1B0 B0right0"/>
    </vehicle>
    <vehicle id="1199" depart="1998.33">
        <route edges="bottom1B0 B0A0 A0bottom0"/>
    </vehicle>
    <vehicle id="1200" depart="2000.00">
        <route edges="right1B1 B1A1 A1left1"/>
    </vehicle>
    <vehicle id="1201" depart="2001.67">
        <route edges="top1B1 B1B0 B0A0 A0left0"/>
    </vehicle>
    <vehicle id="1202" depart="2003.33">
        <route edges="top1B1 B1right1"/>
    </vehicle>
    <vehicle id="1203" depart="2005.00">
        <route edges="left0A0 A0bottom0"/>
    </vehicle>
    <vehicle id="1204" depart="2006.67">
        <route edges="top0A1 A1A0 A0bottom0"/>
    </vehicle>
    <vehicle id="1205" depart="2008.33">
        <route edges="bottom1B0 B0A0 A0A1 A1top0"/>
    </vehicle>
    <vehicle id="1206" depart="2010.00">
        <route edges="bottom1B0 B0A0 A0bottom0"/>
    </vehicle>
    <vehicle id="1207" depart="2011.67">
        <route edges="top0A1 A1A0 A0bottom0"/>
    </vehicle>
    <vehicle id="1208" depart="2013.33">
        <route edges="bottom0A0 A0A1 A1top0"/>
    </vehicle>
    <vehicle id="1209" depart="2015.00">
        <route edges="right1B1 B1B0 B0A0 A0left0"/>
    </vehicle>
    <vehicle id="1210" depart="2016.67">
        <route edges="right0B0 B0A0 A0bottom0"/>
    </vehicle>
    <vehicle id="1211" depart="2018.33">
        <route edges="top1B1 B1right1"/>
    </vehicle>
    <vehicle id="1212" depart="2020.00">
        <route edges="top1B1 B1A1 A1top0"/>
    </vehicle>
    <vehicle id="1213" depart="2021.67">
        <route edges="bottom0A0 A0A1 A1B1 B1right1"/>
    </vehicle>
    <vehicle id="1214" depart="2023.33">
        <route edges="left1A1 A1B1 B1B0 B0right0"/>
    </vehicle>
    <vehicle id="1215" depart="2025.00">
        <route edges="right1B1 B1A1 A1top0"/>
    </vehicle>
    <vehicle id="1216" depart="2026.67">
        <route edges="bottom0A0 A0A1 A1B1 B1top1"/>
    </vehicle>
    <vehicle id="1217" depart="2028.33">
        <route edges="top1B1 B1B0 B0A0 A0bottom0"/>
    </vehicle>
    <vehicle id="1218" depart="2030.00">
        <route edges="right0B0 B0B1 B1top1"/>
    </vehicle>
    <vehicle id="1219" depart="2031.67">
        <route edges="right0B0 B0B1 B1top1"/>
    </vehicle>
    <vehicle id="1220" depart="2033.33">
        <route edges="bottom1B0 B0right0"/>
    </vehicle>
    <vehicle id="1221" depart="2035.00">
        <route edges="top0A1 A1A0 A0bottom0"/>
    </vehicle>
    <vehicle id="1222" depart="2036.67">
        <route edges="bottom1B0 B0B1 B1top1"/>
    </vehicle>
    <vehicle id="1223" depart="2038.33">
        <route edges="top1B1 B1B0 B0right0"/>
    </vehicle>
    <vehicle id="1224" depart="2040.00">
        <route edges="top0A1 A1left1"/>
    </vehicle>
    <vehicle id="1225" depart="2041.67">
        <route edges="top0A1 A1A0 A0left0"/>
    </vehicle>
    <vehicle id="1226" depart="2043.33">
        <route edges="left1A1 A1top0"/>
    </vehicle>
    <vehicle id="1227" depart="2045.00">
        <route edges="right1B1 B1A1 A1A0 A0bottom0"/>
    </vehicle>
    <vehicle id="1228" depart="2046.67">
        <route edges="bottom0A0 A0A1 A1left1"/>
    </vehicle>
    <vehicle id="1229" depart="2048.33">
        <route edges="bottom1B0 B0B1 B1top1"/>
    </vehicle>
    <vehicle id="1230" depart="2050.00">
        <route edges="left1A1 A1B1 B1B0 B0bottom1"/>
    </vehicle>
    <vehicle id="1231" depart="2051.67">
        <route edges="left1A1 A1B1 B1right1"/>
    </vehicle>
    <vehicle id="1232" depart="2053.33">
        <route edges="bottom0A0 A0B0 B0bottom1"/>
    </vehicle>
    <vehicle id="1233" depart="2055.00">
        <route edges="top0A1 A1B1 B1top1"/>
    </vehicle>
    <vehicle id="1234" depart="2056.67">
        <route edges="right0B0 B0A0 A0A1 A1top0"/>
    </vehicle>
    <vehicle id="1235" depart="2058.33">
        <route edges="bottom1B0 B0A0 A0bottom0"/>
    </vehicle>
    <vehicle id="1236" depart="2060.00">
        <route edges="bottom0A0 A0A1 A1left1"/>
    </vehicle>
    <vehicle id="1237" depart="2061.67">
        <route edges="right1B1 B1A1 A1top0"/>
    </vehicle>
    <vehicle id="1238" depart="2063.33">
        <route edges="right0B0 B0A0 A0A1 A1left1"/>
    </vehicle>
    <vehicle id="1239" depart="2065.00">
        <route edges="left0A0 A0A1 A1top0"/>
    </vehicle>
    <vehicle id="1240" depart="2066.67">
        <route edges="bottom0A0 A0A1 A1top0"/>
    </vehicle>
    <vehicle id="1241" depart="2068.33">
        <route edges="bottom1B0 B0right0"/>
    </vehicle>
    <vehicle id="1242" depart="2070.00">
        <route edges="left0A0 A0B0 B0right0"/>
    </vehicle>
    <vehicle id="1243" depart="2071.67">
        <route edges="bottom0A0 A0B0 B0right0"/>
    </vehicle>
    <vehicle id="1244" depart="2073.33">
        <route edges="right1B1 B1A1 A1left1"/>
    </vehicle>
    <vehicle id="1245" depart="2075.00">
        <route edges="top0A1 A1B1 B1right1"/>
    </vehicle>
    <vehicle id="1246" depart="2076.67">
        <route edges="top1B1 B1B0 B0right0"/>
    </vehicle>
    <vehicle id="1247" depart="2078.33">
        <route edges="left1A1 A1B1 B1B0 B0bottom1"/>
    </vehicle>
    <vehicle id="1248" depart="2080.00">
        <route edges="top0A1 A1left1"/>
    </vehicle>
    <vehicle id="1249" depart="2081.67">
        <route edges="top1B1 B1right1"/>
    </vehicle>
    <vehicle id="1250" depart="2083.33">
        <route edges="bottom0A0 A0A1 A1B1 B1right1"/>
    </vehicle>
    <vehicle id="1251" depart="2085.00">
        <route edges="left1A1 A1B1 B1B0 B0right0"/>
    </vehicle>
    <vehicle id="1252" depart="2086.67">
        <route edges="right1B1 B1A1 A1top0"/>
    </vehicle>
    <vehicle id="1253" depart="2088.33">
        <route edges="top1B1 B1B0 B0A0 A0bottom0"/>
    </vehicle>
    <vehicle id="1254" depart="2090.00">
        <route edges="top1B1 B1right1"/>
    </vehicle>
    <vehicle id="1255" depart="2091.67">
        <route edges="right0B0 B0B1 B1right1"/>
    </vehicle>
    <vehicle id="1256" depart="2093.33">
        <route edges="left0A0 A0A1 A1top0"/>
    </vehicle>
    <vehicle id="1257" depart="2095.00">
        <route edges="bottom0A0 A0A1 A1B1 B1top1"/>
    </vehicle>
    <vehicle id="1258" depart="2096.67">
        <route edges="top0A1 A1B1 B1B0 B0bottom1"/>
    </vehicle>
    <vehicle id="1259" depart="2098.33">
        <route edges="right0B0 B0B1 B1right1"/>
    </vehicle>
    <vehicle id="1260" depart="2100.00">
        <route edges="right1B1 B1B0 B0bottom1"/>
    </vehicle>
    <vehicle id="1261" depart="2101.67">
        <route edges="top1B1 B1A1 A1left1"/>
    </vehicle>
    <vehicle id="1262" depart="2103.33">
        <route edges="left1A1 A1B1 B1top1"/>
    </vehicle>
    <vehicle id="1263" depart="2105.00">
        <route edges="left1A1 A1A0 A0left0"/>
    </vehicle>
    <vehicle id="1264" depart="2106.67">
        <route edges="bottom1B0 B0A0 A0A1 A1top0"/>
    </vehicle>
    <vehicle id="1265" depart="2108.33">
        <route edges="top1B1 B1B0 B0right0"/>
    </vehicle>
    <vehicle id="1266" depart="2110.00">
        <route edges="right0B0 B0B1 B1top1"/>
    </vehicle>
    <vehicle id="1267" depart="2111.67">
        <route edges="left1A1 A1top0"/>
    </vehicle>
    <vehicle id="1268" depart="2113.33">
        <route edges="right1B1 B1B0 B0A0 A0left0"/>
    </vehicle>
    <vehicle id="1269" depart="2115.00">
        <route edges="right1B1 B1A1 A1left1"/>
    </vehicle>
    <vehicle id="1270" depart="2116.67">
        <route edges="left0A0 A0A1 A1left1"/>
    </vehicle>
    <vehicle id="1271" depart="2118.33">
        <route edges="bottom0A0 A0A1 A1B1 B1top1"/>
    </vehicle>
    <vehicle id="1272" depart="2120.00">
        <route edges="left1A1 A1B1 B1right1"/>
    </vehicle>
    <vehicle id="1273" depart="2121.67">
        <route edges="top0A1 A1A0 A0bottom0"/>
    </vehicle>
    <vehicle id="1274" depart="2123.33">
        <route edges="bottom0A0 A0B0 B0right0"/>
    </vehicle>
    <vehicle id="1275" depart="2125.00">
        <route edges="bottom0A0 A0A1 A1top0"/>
    </vehicle>
    <vehicle id="1276" depart="2126.67">
        <route edges="top0A1 A1A0 A0bottom0"/>
    </vehicle>
    <vehicle id="1277" depart="2128.33">
        <route edges="top0A1 A1B1 B1top1"/>
    </vehicle>
    <vehicle id="1278" depart="2130.00">
        <route edges="top1B1 B1B0 B0bottom1"/>
    </vehicle>
    <vehicle id="1279" depart="2131.67">
        <route edges="top0A1 A1A0 A0left0"/>
    </vehicle>
    <vehicle id="1280" depart="2133.33">
        <route edges="right0B0 B0B1 B1top1"/>
    </vehicle>
    <vehicle id="1281" depart="2135.00">
        <route edges="top0A1 A1A0 A0left0"/>
    </vehicle>
    <vehicle id="1282" depart="2136.67">
        <route edges="right0B0 B0B1 B1right1"/>
    </vehicle>
    <vehicle id="1283" depart="2138.33">
        <route edges="right1B1 B1A1 A1left1"/>
    </vehicle>
    <vehicle id="1284" depart="2140.00">
        <route edges="top0A1 A1B1 B1top1"/>
    </vehicle>
    <vehicle id="1285" depart="2141.67">
        <route edges="top0A1 A1A0 A0bottom0"/>
    </vehicle>
    <vehicle id="1286" depart="2143.33">
        <route edges="bottom0A0 A0B0 B0bottom1"/>
    </vehicle>
    <vehicle id="1287" depart="2145.00">
        <route edges="top0A1 A1A0 A0bottom0"/>
    </vehicle>
    <vehicle id="1288" depart="2146.67">
        <route edges="left0A0 A0A1 A1left1"/>
    </vehicle>
    <vehicle id="1289" depart="2148.33">
        <route edges="bottom0A0 A0A1 A1B1 B1top1"/>
    </vehicle>
    <vehicle id="1290" depart="2150.00">
        <route edges="bottom1B0 B0right0"/>
    </vehicle>
    <vehicle id="1291" depart="2151.67">
        <route edges="top0A1 A1B1 B1B0 B0bottom1"/>
    </vehicle>
    <vehicle id="1292" depart="2153.33">
        <route edges="left0A0 A0B0 B0right0"/>
    </vehicle>
    <vehicle id="1293" depart="2155.00">
        <route edges="bottom0A0 A0A1 A1top0"/>
    </vehicle>
    <vehicle id="1294" depart="2156.67">
        <route edges="right1B1 B1A1 A1left1"/>
    </vehicle>
    <vehicle id="1295" depart="2158.33">
        <route edges="left0A0 A0A1 A1B1 B1right1"/>
    </vehicle>
    <vehicle id="1296" depart="2160.00">
        <route edges="bottom1B0 B0B1 B1top1"/>
    </vehicle>
    <vehicle id="1297" depart="2161.67">
        <route edges="bottom1B0 B0A0 A0left0"/>
    </vehicle>
    <vehicle id="1298" depart="2163.33">
        <route edges="right0B0 B0A0 A0left0"/>
    </vehicle>
    <vehicle id="1299" depart="2165.00">
        <route edges="top0A1 A1left1"/>
    </vehicle>
    <vehicle id="1300" depart="2166.67">
        <route edges="bottom1B0 B0right0"/>
    </vehicle>
    <vehicle id="1301" depart="2168.33">
        <route edges="left1A1 A1B1 B1B0 B0bottom1"/>
    </vehicle>
    <vehicle id="1302" depart="2170.00">
        <route edges="left0A0 A0B0 B0bottom1"/>
    </vehicle>
    <vehicle id="1303" depart="2171.67">
        <route edges="bottom1B0 B0A0 A0left0"/>
    </vehicle>
    <vehicle id="1304" depart="2173.33">
        <route edges="top0A1 A1A0 A0left0"/>
    </vehicle>
    <vehicle id="1305" depart="2175.00">
        <route edges="left0A0 A0A1 A1B1 B1right1"/>
    </vehicle>
    <vehicle id="1306" depart="2176.67">
        <route edges="top1B1 B1right1"/>
    </vehicle>
    <vehicle id="1307" depart="2178.33">
        <route edges="bottom1B0 B0B1 B1right1"/>
    </vehicle>
    <vehicle id="1308" depart="2180.00">
        <route edges="bottom0A0 A0A1 A1B1 B1right1"/>
    </vehicle>
    <vehicle id="1309" depart="2181.67">
        <route edges="left1A1 A1A0 A0left0"/>
    </vehicle>
    <vehicle id="1310" depart="2183.33">
        <route edges="bottom1B0 B0B1 B1A1 A1left1"/>
    </vehicle>
    <vehicle id="1311" depart="2185.00">
        <route edges="top0A1 A1left1"/>
    </vehicle>
    <vehicle id="1312" depart="2186.67">
        <route edges="right1B1 B1B0 B0bottom1"/>
    </vehicle>
    <vehicle id="1313" depart="2188.33">
        <route edges="bottom1B0 B0A0 A0left0"/>
    </vehicle>
    <vehicle id="1314" depart="2190.00">
        <route edges="right0B0 B0A0 A0bottom0"/>
    </vehicle>
    <vehicle id="1315" depart="2191.67">
        <route edges="bottom0A0 A0A1 A1B1 B1top1"/>
    </vehicle>
    <vehicle id="1316" depart="2193.33">
        <route edges="top0A1 A1A0 A0B0 B0right0"/>
    </vehicle>
    <vehicle id="1317" depart="2195.00">
        <route edges="left0A0 A0B0 B0B1 B1top1"/>
    </vehicle>
    <vehicle id="1318" depart="2196.67">
        <route edges="bottom0A0 A0B0 B0right0"/>
    </vehicle>
    <vehicle id="1319" depart="2198.33">
        <route edges="right1B1 B1A1 A1left1"/>
    </vehicle>
    <vehicle id="1320" depart="2200.00">
        <route edges="top0A1 A1A0 A0left0"/>
    </vehicle>
    <vehicle id="1321" depart="2201.67">
        <route edges="left0A0 A0A1 A1left1"/>
    </vehicle>
    <vehicle id="1322" depart="2203.33">
        <route edges="top0A1 A1left1"/>
    </vehicle>
    <vehicle id="1323" depart="2205.00">
        <route edges="top1B1 B1right1"/>
    </vehicle>
    <vehicle id="1324" depart="2206.67">
        <route edges="left0A0 A0A1 A1left1"/>
    </vehicle>
    <vehicle id="1325" depart="2208.33">
        <route edges="bottom0A0 A0A1 A1B1 B1right1"/>
    </vehicle>
    <vehicle id="1326" depart="2210.00">
        <route edges="top0A1 A1A0 A0left0"/>
    </vehicle>
    <vehicle id="1327" depart="2211.67">
        <route edges="left0A0 A0bottom0"/>
    </vehicle>
    <vehicle id="1328" depart="2213.33">
        <route edges="right0B0 B0B1 B1top1"/>
    </vehicle>
    <vehicle id="1329" depart="2215.00">
        <route edges="bottom1B0 B0B1 B1right1"/>
    </vehicle>
    <vehicle id="1330" depart="2216.67">
        <route edges="top0A1 A1B1 B1B0 B0bottom1"/>
    </vehicle>
    <vehicle id="1331" depart="2218.33">
        <route edges="right0B0 B0A0 A0bottom0"/>
    </vehicle>
    <vehicle id="1332" depart="2220.00">
        <route edges="top1B1 B1A1 A1top0"/>
    </vehicle>
    <vehicle id="1333" depart="2221.67">
        <route edges="left1A1 A1B1 B1right1"/>
    </vehicle>
    <vehicle id="1334" depart="2223.33">
        <route edges="right1B1 B1B0 B0A0 A0left0"/>
    </vehicle>
    <vehicle id="1335" depart="2225.00">
        <route edges="left0A0 A0B0 B0bottom1"/>
    </vehicle>
    <vehicle id="1336" depart="2226.67">
        <route edges="bottom0A0 A0A1 A1left1"/>
    </vehicle>
    <vehicle id="1337" depart="2228.33">
        <route edges="top0A1 A1left1"/>
    </vehicle>
    <vehicle id="1338" depart="2230.00">
        <route edges="right1B1 B1A1 A1left1"/>
    </vehicle>
    <vehicle id="1339" depart="2231.67">
        <route edges="bottom1B0 B0B1 B1A1 A1left1"/>
    </vehicle>
    <vehicle id="1340" depart="2233.33">
        <route edges="left0A0 A0A1 A1left1"/>
    </vehicle>
    <vehicle id="1341" depart="2235.00">
        <route edges="left0A0 A0B0 B0B1 B1top1"/>
    </vehicle>
    <vehicle id="1342" depart="2236.67">
        <route edges="right0B0 B0A0 A0A1 A1top0"/>
    </vehicle>
    <vehicle id="1343" depart="2238.33">
        <route edges="left0A0 A0A1 A1left1"/>
    </vehicle>
    <vehicle id="1344" depart="2240.00">
        <route edges="top0A1 A1left1"/>
    </vehicle>
    <vehicle id="1345" depart="2241.67">
        <route edges="bottom1B0 B0A0 A0A1 A1top0"/>
    </vehicle>
    <vehicle id="1346" depart="2243.33">
        <route edges="right1B1 B1top1"/>
    </vehicle>
    <vehicle id="1347" depart="2245.00">
        <route edges="bottom1B0 B0B1 B1top1"/>
    </vehicle>
    <vehicle id="1348" depart="2246.67">
        <route edges="bottom0A0 A0B0 B0bottom1"/>
    </vehicle>
    <vehicle id="1349" depart="2248.33">
        <route edges="top1B1 B1A1 A1left1"/>
    </vehicle>
    <vehicle id="1350" depart="2250.00">
        <route edges="right0B0 B0A0 A0A1 A1left1"/>
    </vehicle>
    <vehicle id="1351" depart="2251.67">
        <route edges="left1A1 A1A0 A0bottom0"/>
    </vehicle>
    <vehicle id="1352" depart="2253.33">
        <route edges="bottom1B0 B0A0 A0bottom0"/>
    </vehicle>
    <vehicle id="1353" depart="2255.00">
        <route edges="bottom1B0 B0B1 B1A1 A1left1"/>
    </vehicle>
    <vehicle id="1354" depart="2256.67">
        <route edges="left1A1 A1B1 B1B0 B0right0"/>
    </vehicle>
    <vehicle id="1355" depart="2258.33">
        <route edges="right0B0 B0A0 A0bottom0"/>
    </vehicle>
    <vehicle id="1356" depart="2260.00">
        <route edges="bottom0A0 A0A1 A1top0"/>
    </vehicle>
    <vehicle id="1357" depart="2261.67">
        <route edges="bottom1B0 B0B1 B1right1"/>
    </vehicle>
    <vehicle id="1358" depart="2263.33">
        <route edges="right0B0 B0A0 A0left0"/>
    </vehicle>
    <vehicle id="1359" depart="2265.00">
        <route edges="top0A1 A1left1"/>
    </vehicle>
    <vehicle id="1360" depart="2266.67">
        <route edges="bottom1B0 B0A0 A0bottom0"/>
    </vehicle>
    <vehicle id="1361" depart="2268.33">
        <route edges="left1A1 A1B1 B1top1"/>
    </vehicle>
    <vehicle id="1362" depart="2270.00">
        <route edges="right1B1 B1B0 B0right0"/>
    </vehicle>
    <vehicle id="1363" depart="2271.67">
        <route edges="left1A1 A1top0"/>
    </vehicle>
    <vehicle id="1364" depart="2273.33">
        <route edges="left0A0 A0B0 B0bottom1"/>
    </vehicle>
    <vehicle id="1365" depart="2275.00">
        <route edges="left1A1 A1A0 A0left0"/>
    </vehicle>
    <vehicle id="1366" depart="2276.67">
        <route edges="right0B0 B0A0 A0bottom0"/>
    </vehicle>
    <vehicle id="1367" depart="2278.33">
        <route edges="bottom1B0 B0B1 B1top1"/>
    </vehicle>
    <vehicle id="1368" depart="2280.00">
        <route edges="top1B1 B1A1 A1top0"/>
    </vehicle>
    <vehicle id="1369" depart="2281.67">
        <route edges="bottom0A0 A0B0 B0right0"/>
    </vehicle>
    <vehicle id="1370" depart="2283.33">
        <route edges="right1B1 B1B0 B0A0 A0left0"/>
    </vehicle>
    <vehicle id="1371" depart="2285.00">
        <route edges="top0A1 A1left1"/>
    </vehicle>
    <vehicle id="1372" depart="2286.67">
        <route edges="left0A0 A0bottom0"/>
    </vehicle>
    <vehicle id="1373" depart="2288.33">
        <route edges="right0B0 B0B1 B1right1"/>
    </vehicle>
    <vehicle id="1374" depart="2290.00">
        <route edges="right1B1 B1A1 A1left1"/>
    </vehicle>
    <vehicle id="1375" depart="2291.67">
        <route edges="left0A0 A0bottom0"/>
    </vehicle>
    <vehicle id="1376" depart="2293.33">
        <route edges="bottom1B0 B0B1 B1A1 A1left1"/>
    </vehicle>
    <vehicle id="1377" depart="2295.00">
        <route edges="bottom1B0 B0A0 A0bottom0"/>
    </vehicle>
    <vehicle id="1378" depart="2296.67">
        <route edges="left1A1 A1A0 A0bottom0"/>
    </vehicle>
    <vehicle id="1379" depart="2298.33">
        <route edges="right0B0 B0A0 A0bottom0"/>
    </vehicle>
</routes>
