<?xml version="1.0" encoding="utf-8"?>
<!DOCTYPE TS>
<TS version="2.1" language="de_DE">
<context>
    <name>CampaignPlots</name>
    <message>
        <source>pass distance [mm]</source>
        <translation>Passierabstand [mm]</translation>
    </message>
    <message>
        <source>base effort P [% of depth]</source>
        <translation>Basisaufwand P [% der Tiefe]</translation>
    </message>
    <message>
        <source>template effort P [% of depth]</source>
        <translation>Template-Aufwand P [% der Tiefe]</translation>
    </message>
    <message>
        <source>%1 per controller, %2 (all targets, %3 sample runs)</source>
        <translation>%1 je Regler, %2 (alle Ziele, %3 Stichprobenläufe)</translation>
    </message>
    <message>
        <source>controller (1, 2, … as in the legend)</source>
        <translation>Regler (1, 2, … wie in der Legende)</translation>
    </message>
    <message>
        <source>Pass distance, target %1, %2</source>
        <translation>Passierabstand, Ziel %1, %2</translation>
    </message>
    <message>
        <source>pass distance to the target [mm]</source>
        <translation>Passierabstand zum Ziel [mm]</translation>
    </message>
    <message>
        <source>sample runs</source>
        <translation>Stichprobenläufe</translation>
    </message>
</context>
<context>
    <name>ChartView</name>
    <message>
        <source>Drag a rectangle to zoom, right-click to see all the data again; click a legend entry to hide or show its series</source>
        <translation>Ein Rechteck aufziehen zum Vergrößern, Rechtsklick zeigt wieder alle Daten; ein Klick auf einen Legendeneintrag blendet seine Reihe aus oder ein</translation>
    </message>
</context>
<context>
    <name>CoreWords</name>
    <message>
        <source>slice image file</source>
        <translation>Schnittbilddatei</translation>
    </message>
    <message>
        <source>slice image pixel spacing (x)</source>
        <translation>Pixelabstand des Schnittbilds (x)</translation>
    </message>
    <message>
        <source>slice image pixel spacing (y)</source>
        <translation>Pixelabstand des Schnittbilds (y)</translation>
    </message>
    <message>
        <source>slice image origin (x)</source>
        <translation>Ursprung des Schnittbilds (x)</translation>
    </message>
    <message>
        <source>slice image origin (y)</source>
        <translation>Ursprung des Schnittbilds (y)</translation>
    </message>
    <message>
        <source>Controller</source>
        <translation>Regler</translation>
    </message>
    <message>
        <source>Which controller (see needlelab study --help)</source>
        <translation>Welcher Regler (siehe needlelab study --help)</translation>
    </message>
    <message>
        <source>Label</source>
        <translation>Bezeichnung</translation>
    </message>
    <message>
        <source>How tables and plots name the run</source>
        <translation>Wie Tabellen und Diagramme den Lauf nennen</translation>
    </message>
    <message>
        <source>Gains Kp (x, y, slope)</source>
        <translation>Verstärkungen Kp (x, y, Steigung)</translation>
    </message>
    <message>
        <source>1/step</source>
        <translation>1/Schritt</translation>
    </message>
    <message>
        <source>Proportional gains on the tip error [x, y, slope]: the fraction of the error removed per step</source>
        <translation>Proportionale Verstärkungen auf den Fehler der Spitze [x, y, Steigung]: der Anteil des Fehlers, der je Schritt abgebaut wird</translation>
    </message>
    <message>
        <source>Regulate lateral steps</source>
        <translation>Seitliche Schritte begrenzen</translation>
    </message>
    <message>
        <source>Scale both lateral steps down so that the larger stays within the lateral step bound (the paper&apos;s thresholding of the data-driven controller)</source>
        <translation>Beide seitlichen Schritte so verkleinern, dass der größere innerhalb der seitlichen Schrittgrenze bleibt (die Schwellwertbildung des datengetriebenen Reglers im Paper)</translation>
    </message>
    <message>
        <source>Lateral step bound</source>
        <translation>Seitliche Schrittgrenze</translation>
    </message>
    <message>
        <source>mm</source>
        <translation>mm</translation>
    </message>
    <message>
        <source>Largest |Δy_base| or |Δy_template| per step when regulating</source>
        <translation>Größtes |Δy_base| oder |Δy_template| je Schritt beim Begrenzen</translation>
    </message>
    <message>
        <source>Exploratory move</source>
        <translation>Erkundungsbewegung</translation>
    </message>
    <message>
        <source>Size of the one move per input from which the data-driven controller estimates J⁽⁰⁾; 0: it follows the sensor&apos;s lateral noise σ, 4σ within [0.1, 2] mm (0.1 mm with the ideal sensor, 2 mm with a 0.5 mm tracker)</source>
        <translation>Größe der einen Bewegung je Eingang, aus der der datengetriebene Regler J⁽⁰⁾ schätzt; 0: sie folgt dem seitlichen Rauschen σ des Sensors, 4σ, zwischen 0,1 und 2 mm (0,1 mm mit dem idealen Sensor, 2 mm mit einem 0,5-mm-Tracker)</translation>
    </message>
    <message>
        <source>Broyden minimum step</source>
        <translation>Broyden-Mindestschritt</translation>
    </message>
    <message>
        <source>No Broyden update after a move shorter than this</source>
        <translation>Keine Broyden-Aktualisierung nach einer Bewegung, die kürzer ist als dies</translation>
    </message>
    <message>
        <source>Model modulus scale</source>
        <translation>Modulfaktor des Modells</translation>
    </message>
    <message>
        <source>×</source>
        <translation>×</translation>
    </message>
    <message>
        <source>The mechanics-based controller&apos;s model: every layer&apos;s μ = the plant&apos;s × this (1.5: +50 %, 0.5: −50 %)</source>
        <translation>Das Modell des mechanikbasierten Reglers: das μ jeder Schicht = das der Strecke × dies (1,5: +50 %, 0,5: −50 %)</translation>
    </message>
    <message>
        <source>Difference step ε</source>
        <translation>Differenzenschritt ε</translation>
    </message>
    <message>
        <source>Step of the model&apos;s central differences (and the scale of the exact Jacobian&apos;s insertion derivative)</source>
        <translation>Schritt der zentralen Differenzen des Modells (und der Maßstab der Ableitung nach der Einführung in der exakten Jacobi-Matrix)</translation>
    </message>
    <message>
        <source>Insertion step bound</source>
        <translation>Grenze des Einführschritts</translation>
    </message>
    <message>
        <source>Largest |Δx_base| per step; the insertion is clipped, the lateral steps are not</source>
        <translation>Größtes |Δx_base| je Schritt; die Einführung wird gekappt, die seitlichen Schritte nicht</translation>
    </message>
    <message>
        <source>Lateral workspace ±</source>
        <translation>Seitlicher Arbeitsraum ±</translation>
    </message>
    <message>
        <source>Base and template stay within ±this of the axis (at most the model&apos;s lateral range)</source>
        <translation>Basis und Template bleiben innerhalb ±dies um die Achse (höchstens der seitliche Bereich des Modells)</translation>
    </message>
    <message>
        <source>Condition bound</source>
        <translation>Konditionsschranke</translation>
    </message>
    <message>
        <source>Damped least squares when cond(J) exceeds this</source>
        <translation>Gedämpfte kleinste Quadrate, wenn cond(J) dies übersteigt</translation>
    </message>
    <message>
        <source>Goal tolerance</source>
        <translation>Zieltoleranz</translation>
    </message>
    <message>
        <source>Success when the tip is this close to the target in (x, y)</source>
        <translation>Erfolg, wenn die Spitze so nahe am Ziel ist, in (x, y)</translation>
    </message>
    <message>
        <source>Step limit</source>
        <translation>Schrittlimit</translation>
    </message>
    <message>
        <source>steps</source>
        <translation>Schritte</translation>
    </message>
    <message>
        <source>The run fails after this many steps</source>
        <translation>Der Lauf scheitert nach so vielen Schritten</translation>
    </message>
    <message>
        <source>Safety stretch</source>
        <translation>Sicherheitsdehnung</translation>
    </message>
    <message>
        <source>Abort when the tissue stretch λ falls below this (over-compression)</source>
        <translation>Abbruch, wenn die Gewebedehnung λ unter dies fällt (Überkompression)</translation>
    </message>
    <message>
        <source>Overshoot limit</source>
        <translation>Überschreitungsgrenze</translation>
    </message>
    <message>
        <source>Abort when the tip passes the target depth by more than this</source>
        <translation>Abbruch, wenn die Spitze die Zieltiefe um mehr als dies überschreitet</translation>
    </message>
    <message>
        <source>Sensor</source>
        <translation>Sensor</translation>
    </message>
    <message>
        <source>How the tip is measured (ideal: the true tip)</source>
        <translation>Wie die Spitze gemessen wird (ideal: die wahre Spitze)</translation>
    </message>
    <message>
        <source>the true tip (the paper&apos;s experiment)</source>
        <translation>die wahre Spitze (das Experiment des Papers)</translation>
    </message>
    <message>
        <source>an electromagnetic tracker at the tip: normal noise S mm on x and y, K on the slope (default S/20 mm)</source>
        <translation>ein elektromagnetischer Tracker an der Spitze: normalverteiltes Rauschen S mm auf x und y, K auf der Steigung (Vorgabe S/20 mm)</translation>
    </message>
    <message>
        <source>2-D ultrasound localisation: noise S mm, no detection with probability D per step</source>
        <translation>2-D-Ultraschall-Lokalisierung: Rauschen S mm, keine Erkennung mit Wahrscheinlichkeit D je Schritt</translation>
    </message>
    <message>
        <source>fibre-Bragg shape sensing: curvature noise K per mm every 0.5 mm, integrated to the tip</source>
        <translation>Faser-Bragg-Formmessung: Krümmungsrauschen K je mm alle 0,5 mm, bis zur Spitze integriert</translation>
    </message>
    <message>
        <source>Random seed</source>
        <translation>Startwert</translation>
    </message>
    <message>
        <source>Seed of the run&apos;s random generator (sensor noise)</source>
        <translation>Startwert des Zufallsgenerators des Laufs (Sensorrauschen)</translation>
    </message>
    <message>
        <source>Tip filter</source>
        <translation>Spitzenfilter</translation>
    </message>
    <message>
        <source>How the controller estimates the tip from the measurements</source>
        <translation>Wie der Regler die Spitze aus den Messungen schätzt</translation>
    </message>
    <message>
        <source>the controller uses each measurement as it is</source>
        <translation>der Regler nimmt jede Messung, wie sie ist</translation>
    </message>
    <message>
        <source>a Kalman filter: the tip advances along its heading as the needle is inserted, the lateral inputs&apos; predicted effect with an uncertainty growing with the move, the prior widened when the innovations say it is too confident (process noise process_noise_mm, process_noise_slope)</source>
        <translation>ein Kalman-Filter: die Spitze rückt beim Einführen der Nadel entlang ihrer Richtung vor, die vorhergesagte Wirkung der seitlichen Eingänge mit einer Unsicherheit, die mit der Bewegung wächst, die Vorhersage verbreitert, wenn die Innovationen sagen, dass sie zu sicher ist (Prozessrauschen process_noise_mm, process_noise_slope)</translation>
    </message>
    <message>
        <source>Process noise (x, y)</source>
        <translation>Prozessrauschen (x, y)</translation>
    </message>
    <message>
        <source>Kalman filter: how far the tip may move per step beyond its prediction (the insertion kinematics and the lateral inputs&apos; predicted effect)</source>
        <translation>Kalman-Filter: wie weit sich die Spitze je Schritt über ihre Vorhersage hinaus bewegen darf (die Kinematik der Einführung und die vorhergesagte Wirkung der seitlichen Eingänge)</translation>
    </message>
    <message>
        <source>Process noise (slope)</source>
        <translation>Prozessrauschen (Steigung)</translation>
    </message>
    <message>
        <source>Kalman filter: the same for the tip slope</source>
        <translation>Kalman-Filter: dasselbe für die Steigung der Spitze</translation>
    </message>
    <message>
        <source>Target sensor</source>
        <translation>Zielsensor</translation>
    </message>
    <message>
        <source>How the target is seen: ideal (where it is, moved with its tissue) or ultrasound:S (a noisy observation of S mm each step; the controller aims at its running estimate)</source>
        <translation>Wie das Ziel gesehen wird: ideal (wo es ist, mit seinem Gewebe bewegt) oder ultrasound:S (eine verrauschte Beobachtung mit S mm je Schritt; der Regler zielt auf seine laufende Schätzung)</translation>
    </message>
    <message>
        <source>the target where it is (moved with its tissue)</source>
        <translation>das Ziel, wo es ist (mit seinem Gewebe bewegt)</translation>
    </message>
    <message>
        <source>the target seen with 0.5 mm noise each step; aimed at its estimate</source>
        <translation>das Ziel mit 0,5 mm Rauschen je Schritt gesehen; auf seine Schätzung gezielt</translation>
    </message>
    <message>
        <source>the target seen with 1 mm noise each step; aimed at its estimate</source>
        <translation>das Ziel mit 1 mm Rauschen je Schritt gesehen; auf seine Schätzung gezielt</translation>
    </message>
    <message>
        <source>Inputs</source>
        <translation>Eingänge</translation>
    </message>
    <message>
        <source>The inputs the controller moves, any of insert (x_base), base (y_base), template (y_template), bevel (the fraction of the next step&apos;s contact points placed with the bevel turned by 180°; needs insert); the others stay where they start</source>
        <translation>Die Eingänge, die der Regler bewegt, beliebige aus insert (x_base), base (y_base), template (y_template), bevel (der Anteil der Kontaktpunkte des nächsten Schritts, die mit um 180° gedrehter Fase gesetzt werden; braucht insert); die anderen bleiben, wo sie beginnen</translation>
    </message>
    <message>
        <source>all three inputs</source>
        <translation>alle drei Eingänge</translation>
    </message>
    <message>
        <source>the base held</source>
        <translation>die Basis festgehalten</translation>
    </message>
    <message>
        <source>the template held</source>
        <translation>das Template festgehalten</translation>
    </message>
    <message>
        <source>the insertion held</source>
        <translation>die Einführung festgehalten</translation>
    </message>
    <message>
        <source>bevel steering: the insertion and the bevel&apos;s turns</source>
        <translation>Fasensteuerung: die Einführung und die Drehungen der Fase</translation>
    </message>
    <message>
        <source>shape manipulation and bevel steering together</source>
        <translation>Formsteuerung und Fasensteuerung zusammen</translation>
    </message>
    <message>
        <source>Outputs</source>
        <translation>Ausgänge</translation>
    </message>
    <message>
        <source>The tip outputs it steers, any of x, y, slope</source>
        <translation>Die Ausgänge der Spitze, die er steuert, beliebige aus x, y, slope</translation>
    </message>
    <message>
        <source>all three outputs</source>
        <translation>alle drei Ausgänge</translation>
    </message>
    <message>
        <source>the tip&apos;s position, not its slope</source>
        <translation>die Position der Spitze, nicht ihre Steigung</translation>
    </message>
    <message>
        <source>the lateral position and the slope</source>
        <translation>die seitliche Position und die Steigung</translation>
    </message>
    <message>
        <source>the depth and the slope</source>
        <translation>die Tiefe und die Steigung</translation>
    </message>
    <message>
        <source>Output weights (x, y, slope)</source>
        <translation>Ausgangsgewichte (x, y, Steigung)</translation>
    </message>
    <message>
        <source>Weights of the least-squares step when there are fewer inputs than outputs, and of the constrained step&apos;s tracking; 0, 0, 0: the gains Kp</source>
        <translation>Gewichte des Kleinste-Quadrate-Schritts bei weniger Eingängen als Ausgängen und der Zielverfolgung des beschränkten Schritts; 0, 0, 0: die Verstärkungen Kp</translation>
    </message>
    <message>
        <source>Redundancy</source>
        <translation>Redundanz</translation>
    </message>
    <message>
        <source>More inputs than outputs: what the step does in the null space of J</source>
        <translation>Mehr Eingänge als Ausgänge: was der Schritt im Nullraum von J tut</translation>
    </message>
    <message>
        <source>the smallest step</source>
        <translation>der kleinste Schritt</translation>
    </message>
    <message>
        <source>pull base and template back to their start in the null space</source>
        <translation>Basis und Template im Nullraum zu ihrem Start zurückziehen</translation>
    </message>
    <message>
        <source>raise the model&apos;s minimum tissue stretch in the null space (model-based)</source>
        <translation>die minimale Gewebedehnung des Modells im Nullraum erhöhen (modellbasiert)</translation>
    </message>
    <message>
        <source>Null-space gain</source>
        <translation>Nullraum-Verstärkung</translation>
    </message>
    <message>
        <source>min-effort: the fraction of the base and template offsets pulled back per step</source>
        <translation>min-effort: der Anteil der Versätze von Basis und Template, der je Schritt zurückgezogen wird</translation>
    </message>
    <message>
        <source>Stretch ascent</source>
        <translation>Dehnungsanstieg</translation>
    </message>
    <message>
        <source>max-stretch: the null-space move per step along the stretch gradient</source>
        <translation>max-stretch: die Nullraum-Bewegung je Schritt entlang des Dehnungsgradienten</translation>
    </message>
    <message>
        <source>Base budget ±</source>
        <translation>Basisbudget ±</translation>
    </message>
    <message>
        <source>The base never moves further than this from where it started (0: no budget)</source>
        <translation>Die Basis bewegt sich nie weiter als dies von ihrem Start weg (0: kein Budget)</translation>
    </message>
    <message>
        <source>Template budget ±</source>
        <translation>Template-Budget ±</translation>
    </message>
    <message>
        <source>The template never moves further than this from where it started (0: no budget)</source>
        <translation>Das Template bewegt sich nie weiter als dies von seinem Start weg (0: kein Budget)</translation>
    </message>
    <message>
        <source>Minimum stretch</source>
        <translation>Mindestdehnung</translation>
    </message>
    <message>
        <source>Each step keeps the model&apos;s predicted minimum tissue stretch λ at or above this (mechanics-based controllers; 0: off)</source>
        <translation>Jeder Schritt hält die vom Modell vorhergesagte minimale Gewebedehnung λ bei oder über diesem Wert (mechanikbasierte Regler; 0: aus)</translation>
    </message>
    <message>
        <source>Stretch trust region</source>
        <translation>Vertrauensbereich der Dehnung</translation>
    </message>
    <message>
        <source>With a minimum stretch: the largest base and template move per step, within which the model&apos;s linearised stretch prediction holds</source>
        <translation>Mit einer Mindestdehnung: die größte Bewegung von Basis und Template je Schritt, innerhalb der die linearisierte Dehnungsvorhersage des Modells gilt</translation>
    </message>
    <message>
        <source>Prediction horizon</source>
        <translation>Vorhersagehorizont</translation>
    </message>
    <message>
        <source>Predictive controllers: how far ahead of the tip the plan looks, in insertion depth; it is planned in steps of the insertion step bound (at most 30 steps)</source>
        <translation>Prädiktive Regler: wie weit der Plan der Spitze vorausschaut, in Einführtiefe; geplant wird in Schritten der Grenze des Einführschritts (höchstens 30 Schritte)</translation>
    </message>
    <message>
        <source>Move weight</source>
        <translation>Auslenkungsgewicht</translation>
    </message>
    <message>
        <source>mm²/mm²</source>
        <translation>mm²/mm²</translation>
    </message>
    <message>
        <source>Predictive controllers: cost of base and template standing away from their start (the effort), per mm² and predicted step, against the tip error&apos;s weighted mm²</source>
        <translation>Prädiktive Regler: Kosten dafür, dass Basis und Template von ihrem Start entfernt stehen (der Aufwand), je mm² und vorhergesagtem Schritt, gegenüber den gewichteten mm² des Fehlers der Spitze</translation>
    </message>
    <message>
        <source>Rate weight</source>
        <translation>Ratengewicht</translation>
    </message>
    <message>
        <source>Predictive controllers: cost of each base and template move per step, per mm², against the tip error&apos;s weighted mm²</source>
        <translation>Prädiktive Regler: Kosten jeder Bewegung von Basis und Template je Schritt, je mm², gegenüber den gewichteten mm² des Fehlers der Spitze</translation>
    </message>
    <message>
        <source>data-driven (regulated)</source>
        <translation>datengetrieben (begrenzt)</translation>
    </message>
    <message>
        <source>Broyden-updated Jacobian from exploratory moves; lateral steps regulated to the bound</source>
        <translation>Broyden-aktualisierte Jacobi-Matrix aus Erkundungsbewegungen; seitliche Schritte auf die Grenze begrenzt</translation>
    </message>
    <message>
        <source>data-driven (unregulated)</source>
        <translation>datengetrieben (unbegrenzt)</translation>
    </message>
    <message>
        <source>Broyden-updated Jacobian from exploratory moves; lateral steps as computed</source>
        <translation>Broyden-aktualisierte Jacobi-Matrix aus Erkundungsbewegungen; seitliche Schritte wie berechnet</translation>
    </message>
    <message>
        <source>mechanics-based (central differences)</source>
        <translation>mechanikbasiert (zentrale Differenzen)</translation>
    </message>
    <message>
        <source>Jacobian by central differences of a model whose moduli are the plant&apos;s × scale (+50: ×1.5, -50: ×0.5, *S: ×S)</source>
        <translation>Jacobi-Matrix aus zentralen Differenzen eines Modells, dessen Moduln die der Strecke × Faktor sind (+50: ×1,5, -50: ×0,5, *S: ×S)</translation>
    </message>
    <message>
        <source>mechanics-based (exact Jacobian)</source>
        <translation>mechanikbasiert (exakte Jacobi-Matrix)</translation>
    </message>
    <message>
        <source>Jacobian by linearising the model&apos;s equilibrium (one factorisation for all inputs)</source>
        <translation>Jacobi-Matrix durch Linearisieren des Gleichgewichts des Modells (eine Faktorisierung für alle Eingänge)</translation>
    </message>
    <message>
        <source>predictive (model predictive control)</source>
        <translation>prädiktiv (modellprädiktive Regelung)</translation>
    </message>
    <message>
        <source>Plans the moves of the next horizon_mm of insertion with a model whose moduli are the plant&apos;s × scale (+50: ×1.5, -50: ×0.5, *S: ×S); applies the first</source>
        <translation>Plant die Bewegungen der nächsten horizon_mm der Einführung mit einem Modell, dessen Moduln die der Strecke × Faktor sind (+50: ×1,5, -50: ×0,5, *S: ×S); wendet die erste an</translation>
    </message>
    <message>
        <source>no steering (straight insertion)</source>
        <translation>keine Steuerung (gerade Einführung)</translation>
    </message>
    <message>
        <source>The planned straight insertion to the target&apos;s depth, base and template held: the baseline</source>
        <translation>Die geplante gerade Einführung bis zur Tiefe des Ziels, Basis und Template festgehalten: die Vergleichsbasis</translation>
    </message>
    <message>
        <source>data-driven (Broyden)</source>
        <translation>datengetrieben (Broyden)</translation>
    </message>
    <message>
        <source>learns the Jacobian from its own moves: exploratory moves, then Broyden updates</source>
        <translation>lernt die Jacobi-Matrix aus seinen eigenen Bewegungen: Erkundungsbewegungen, dann Broyden-Aktualisierungen</translation>
    </message>
    <message>
        <source>mechanics-based (a model of the needle)</source>
        <translation>mechanikbasiert (ein Modell der Nadel)</translation>
    </message>
    <message>
        <source>takes the Jacobian from a mechanics model of its own, whose moduli are the plant&apos;s × a scale</source>
        <translation>nimmt die Jacobi-Matrix aus einem eigenen Mechanikmodell, dessen Moduln die der Strecke × ein Faktor sind</translation>
    </message>
    <message>
        <source>predictive (a model, over a horizon)</source>
        <translation>prädiktiv (ein Modell, über einen Horizont)</translation>
    </message>
    <message>
        <source>plans the moves of the next horizon of insertion with a mechanics model of its own and applies the first (receding horizon)</source>
        <translation>plant die Bewegungen über den nächsten Horizont der Einführung mit einem eigenen Mechanikmodell und wendet die erste an (gleitender Horizont)</translation>
    </message>
    <message>
        <source>no steering</source>
        <translation>keine Steuerung</translation>
    </message>
    <message>
        <source>the planned straight insertion, base and template held: the baseline</source>
        <translation>die geplante gerade Einführung, Basis und Template festgehalten: die Vergleichsbasis</translation>
    </message>
    <message>
        <source>name</source>
        <translation>Name</translation>
    </message>
    <message>
        <source>The layer&apos;s label</source>
        <translation>Die Bezeichnung der Schicht</translation>
    </message>
    <message>
        <source>start</source>
        <translation>Beginn</translation>
    </message>
    <message>
        <source>Layer begins at this depth from the skin</source>
        <translation>Die Schicht beginnt in dieser Tiefe ab der Haut</translation>
    </message>
    <message>
        <source>end</source>
        <translation>Ende</translation>
    </message>
    <message>
        <source>Layer ends at this depth</source>
        <translation>Die Schicht endet in dieser Tiefe</translation>
    </message>
    <message>
        <source>μ</source>
        <translation>μ</translation>
    </message>
    <message>
        <source>Pa</source>
        <translation>Pa</translation>
    </message>
    <message>
        <source>Ogden shear modulus (stiffness)</source>
        <translation>Ogden-Schubmodul (Steifigkeit)</translation>
    </message>
    <message>
        <source>α</source>
        <translation>α</translation>
    </message>
    <message>
        <source>Ogden exponent (strain hardening)</source>
        <translation>Ogden-Exponent (Verfestigung)</translation>
    </message>
    <message>
        <source>t_ref</source>
        <translation>t_ref</translation>
    </message>
    <message>
        <source>Undeformed tissue extent in the compression direction</source>
        <translation>Unverformte Ausdehnung des Gewebes in Kompressionsrichtung</translation>
    </message>
    <message>
        <source>needle length</source>
        <translation>Nadellänge</translation>
    </message>
    <message>
        <source>Free length from the base clamp to the tip</source>
        <translation>Freie Länge von der Basisklemme bis zur Spitze</translation>
    </message>
    <message>
        <source>outer diameter</source>
        <translation>Außendurchmesser</translation>
    </message>
    <message>
        <source>18 G is 1.27 mm</source>
        <translation>18 G sind 1,27 mm</translation>
    </message>
    <message>
        <source>inner diameter</source>
        <translation>Innendurchmesser</translation>
    </message>
    <message>
        <source>0 for a solid needle</source>
        <translation>0 für eine massive Nadel</translation>
    </message>
    <message>
        <source>Young&apos;s modulus</source>
        <translation>Elastizitätsmodul</translation>
    </message>
    <message>
        <source>MPa</source>
        <translation>MPa</translation>
    </message>
    <message>
        <source>Steel: 200 000 MPa</source>
        <translation>Stahl: 200 000 MPa</translation>
    </message>
    <message>
        <source>element length</source>
        <translation>Elementlänge</translation>
    </message>
    <message>
        <source>Target length of one beam element (smaller: finer mesh, slower)</source>
        <translation>Solllänge eines Balkenelements (kleiner: feineres Netz, langsamer)</translation>
    </message>
    <message>
        <source>template x</source>
        <translation>Template x</translation>
    </message>
    <message>
        <source>Position of the template before the skin (≤ 0)</source>
        <translation>Position des Templates vor der Haut (≤ 0)</translation>
    </message>
    <message>
        <source>template enabled</source>
        <translation>Template aktiv</translation>
    </message>
    <message>
        <source>1: the template holds the needle; 0: no template</source>
        <translation>1: das Template hält die Nadel; 0: kein Template</translation>
    </message>
    <message>
        <source>template clearance</source>
        <translation>Template-Abstand</translation>
    </message>
    <message>
        <source>The template is inactive while it is closer than this to the base clamp</source>
        <translation>Das Template ist inaktiv, solange es der Basisklemme näher ist als dies</translation>
    </message>
    <message>
        <source>template hole pitch</source>
        <translation>Template-Lochabstand</translation>
    </message>
    <message>
        <source>Distance between the template&apos;s rows of holes (5 mm is usual)</source>
        <translation>Abstand zwischen den Lochreihen des Templates (5 mm sind üblich)</translation>
    </message>
    <message>
        <source>template row 0 y</source>
        <translation>Template-Reihe 0 y</translation>
    </message>
    <message>
        <source>Lateral position of the template&apos;s reference row (row 0)</source>
        <translation>Seitliche Position der Bezugsreihe des Templates (Reihe 0)</translation>
    </message>
    <message>
        <source>bevel offset b</source>
        <translation>Fasenversatz b</translation>
    </message>
    <message>
        <source>Offset of each new contact point; its sign is the bevel&apos;s direction</source>
        <translation>Versatz jedes neuen Kontaktpunkts; sein Vorzeichen ist die Richtung der Fase</translation>
    </message>
    <message>
        <source>contact interval Δc</source>
        <translation>Kontaktabstand Δc</translation>
    </message>
    <message>
        <source>Distance between contact points as the tip advances</source>
        <translation>Abstand der Kontaktpunkte, während die Spitze vorrückt</translation>
    </message>
    <message>
        <source>smoothing w</source>
        <translation>Glättung w</translation>
    </message>
    <message>
        <source>Weight of the tip&apos;s deflection in a new contact point (0–1)</source>
        <translation>Gewicht der Auslenkung der Spitze in einem neuen Kontaktpunkt (0–1)</translation>
    </message>
    <message>
        <source>bevel flip cost</source>
        <translation>Kosten einer Fasendrehung</translation>
    </message>
    <message>
        <source>%</source>
        <translation>%</translation>
    </message>
    <message>
        <source>Effort counted per 180° turn of the bevel, in % of the target depth (as P)</source>
        <translation>Aufwand, der je 180°-Drehung der Fase gezählt wird, in % der Zieltiefe (wie P)</translation>
    </message>
    <message>
        <source>stretch clamp λ_min</source>
        <translation>Dehnungsuntergrenze λ_min</translation>
    </message>
    <message>
        <source>Lower clamp of the tissue stretch in the force law</source>
        <translation>Untere Begrenzung der Gewebedehnung im Kraftgesetz</translation>
    </message>
    <message>
        <source>over-compression λ_warn</source>
        <translation>Überkompression λ_warn</translation>
    </message>
    <message>
        <source>Stretch below which the shaft is flagged over-compressed</source>
        <translation>Dehnung, unter der der Schaft als überkomprimiert markiert wird</translation>
    </message>
    <message>
        <source>residual tolerance</source>
        <translation>Residuumstoleranz</translation>
    </message>
    <message>
        <source>N</source>
        <translation>N</translation>
    </message>
    <message>
        <source>Converged when ‖R‖∞ is at most this</source>
        <translation>Konvergiert, wenn ‖R‖∞ höchstens dies ist</translation>
    </message>
    <message>
        <source>constraint tolerance</source>
        <translation>Nebenbedingungstoleranz</translation>
    </message>
    <message>
        <source>... and the template constraint holds to this</source>
        <translation>... und die Template-Nebenbedingung bis auf dies gilt</translation>
    </message>
    <message>
        <source>rounding floor factor</source>
        <translation>Faktor der Rundungsschwelle</translation>
    </message>
    <message>
        <source>On fine meshes the tolerance is raised to this × ε × max|K| × max(1, ‖d‖∞)</source>
        <translation>Auf feinen Netzen wird die Toleranz auf dies × ε × max|K| × max(1, ‖d‖∞) angehoben</translation>
    </message>
    <message>
        <source>rounding floor load fraction</source>
        <translation>Lastanteil der Rundungsschwelle</translation>
    </message>
    <message>
        <source>A residual below the floor counts only where the floor is at most this fraction of the load</source>
        <translation>Ein Residuum unter der Schwelle zählt nur, wo die Schwelle höchstens dieser Anteil der Last ist</translation>
    </message>
    <message>
        <source>rounding step tolerance</source>
        <translation>Schritttoleranz der Rundung</translation>
    </message>
    <message>
        <source>... or once a Newton correction was at most this</source>
        <translation>... oder sobald eine Newton-Korrektur höchstens dies war</translation>
    </message>
    <message>
        <source>Newton iterations</source>
        <translation>Newton-Iterationen</translation>
    </message>
    <message>
        <source>Newton iterations per attempt</source>
        <translation>Newton-Iterationen je Versuch</translation>
    </message>
    <message>
        <source>halvings</source>
        <translation>Halbierungen</translation>
    </message>
    <message>
        <source>Input-increment halvings before giving up</source>
        <translation>Halbierungen des Eingangsinkrements vor dem Aufgeben</translation>
    </message>
    <message>
        <source>Gauss points</source>
        <translation>Gauß-Punkte</translation>
    </message>
    <message>
        <source>Gauss–Legendre points per integration segment (1–5)</source>
        <translation>Gauß-Legendre-Punkte je Integrationsabschnitt (1–5)</translation>
    </message>
    <message>
        <source>split at contact points</source>
        <translation>an Kontaktpunkten teilen</translation>
    </message>
    <message>
        <source>Also split integration segments at contact points (about 3× the work)</source>
        <translation>Integrationsabschnitte auch an Kontaktpunkten teilen (etwa 3× der Aufwand)</translation>
    </message>
    <message>
        <source>contact tolerance</source>
        <translation>Kontakttoleranz</translation>
    </message>
    <message>
        <source>Slack when comparing x_tip with x_last + Δc</source>
        <translation>Spielraum beim Vergleich von x_tip mit x_last + Δc</translation>
    </message>
    <message>
        <source>solve each new point</source>
        <translation>jeden neuen Punkt lösen</translation>
    </message>
    <message>
        <source>Solve every sub-step again after its new contact point (MODEL.md §5; ~25 % slower, the same equilibria within the tolerance)</source>
        <translation>Jeden Teilschritt nach seinem neuen Kontaktpunkt erneut lösen (MODEL.md §5; ~25 % langsamer, dieselben Gleichgewichte innerhalb der Toleranz)</translation>
    </message>
    <message>
        <source>data-driven, regulated</source>
        <translation>datengetrieben, begrenzt</translation>
    </message>
    <message>
        <source>data-driven, unregulated</source>
        <translation>datengetrieben, unbegrenzt</translation>
    </message>
    <message>
        <source>mechanics, true moduli</source>
        <translation>Mechanik, wahre Moduln</translation>
    </message>
    <message>
        <source>mechanics %1 %</source>
        <translation>Mechanik %1 %</translation>
    </message>
    <message>
        <source>mechanics ×%1</source>
        <translation>Mechanik ×%1</translation>
    </message>
    <message>
        <source>%1, linearised J</source>
        <translation>%1, linearisiertes J</translation>
    </message>
    <message>
        <source>predictive, %1</source>
        <translation>prädiktiv, %1</translation>
    </message>
    <message>
        <source>%1, λ ≥ %2</source>
        <translation>%1, λ ≥ %2</translation>
    </message>
    <message>
        <source>%1, base ≤ %2 mm</source>
        <translation>%1, Basis ≤ %2 mm</translation>
    </message>
    <message>
        <source>%1, template ≤ %2 mm</source>
        <translation>%1, Template ≤ %2 mm</translation>
    </message>
    <message>
        <source>target %1 · %2 · %3</source>
        <translation>Ziel %1 · %2 · %3</translation>
    </message>
    <message>
        <source>path</source>
        <translation>Pfad</translation>
    </message>
    <message>
        <source>point</source>
        <translation>Punkt</translation>
    </message>
    <message>
        <source>running</source>
        <translation>läuft</translation>
    </message>
    <message>
        <source>goal reached</source>
        <translation>Ziel erreicht</translation>
    </message>
    <message>
        <source>step limit reached</source>
        <translation>Schrittgrenze erreicht</translation>
    </message>
    <message>
        <source>solver failed</source>
        <translation>Löser gescheitert</translation>
    </message>
    <message>
        <source>safety abort</source>
        <translation>Sicherheitsabbruch</translation>
    </message>
    <message>
        <source>at the target&apos;s depth, off the goal</source>
        <translation>in Zieltiefe, neben dem Ziel</translation>
    </message>
    <message>
        <source>no feasible step</source>
        <translation>kein zulässiger Schritt</translation>
    </message>
    <message>
        <source>controller error</source>
        <translation>Reglerfehler</translation>
    </message>
    <message>
        <source>enters %1 (x %2–%3 mm)</source>
        <translation>dringt in %1 ein (x %2–%3 mm)</translation>
    </message>
    <message>
        <source>passes %1 mm from %2 (x %3–%4 mm)</source>
        <translation>führt %1 mm an %2 vorbei (x %3–%4 mm)</translation>
    </message>
    <message>
        <source>outside the %1 (the biopsy organ), %2 mm from it</source>
        <translation>außerhalb von %1 (dem Biopsieorgan), %2 mm davon entfernt</translation>
    </message>
    <message>
        <source>probes from the plant&apos;s state</source>
        <translation>Sonden vom Zustand der Strecke</translation>
    </message>
    <message>
        <source>Start the mechanics-based controllers&apos; central-difference probes from the plant&apos;s state instead of the model&apos;s own equilibrium there (slower, the same equilibria within the tolerance)</source>
        <translation>Die Sonden der zentralen Differenzen der mechanikbasierten Regler vom Zustand der Strecke statt vom eigenen Gleichgewicht des Modells dort starten (langsamer, dieselben Gleichgewichte innerhalb der Toleranz)</translation>
    </message>
    <message>
        <source>layers end within 1 m of the skin</source>
        <translation>Schichten enden innerhalb von 1 m ab der Haut</translation>
    </message>
    <message>
        <source>soft tissue and gels: 0 to 10 MPa</source>
        <translation>Weichgewebe und Gele: 0 bis 10 MPa</translation>
    </message>
    <message>
        <source>Ogden exponents of soft tissue lie well inside ±30</source>
        <translation>Ogden-Exponenten von Weichgewebe liegen deutlich innerhalb von ±30</translation>
    </message>
    <message>
        <source>an undeformed tissue extent of at least 1 mm; very large values make the tissue linear (a Winkler foundation)</source>
        <translation>eine unverformte Gewebeausdehnung von mindestens 1 mm; sehr große Werte machen das Gewebe linear (eine Winkler-Bettung)</translation>
    </message>
    <message>
        <source>a free needle length from 1 cm to 1 m</source>
        <translation>eine freie Nadellänge von 1 cm bis 1 m</translation>
    </message>
    <message>
        <source>needles from 38 G to 4 mm</source>
        <translation>Nadeln von 38 G bis 4 mm</translation>
    </message>
    <message>
        <source>from polymers to tungsten</source>
        <translation>von Polymeren bis Wolfram</translation>
    </message>
    <message>
        <source>below 0.1 mm the beam&apos;s stiffness (1/h³) buries the tissue load under rounding; above 20 mm the bevel&apos;s contact points are not resolved</source>
        <translation>unter 0,1 mm begräbt die Steifigkeit des Balkens (1/h³) die Gewebelast unter Rundungsfehlern; über 20 mm werden die Kontaktpunkte der Fase nicht aufgelöst</translation>
    </message>
    <message>
        <source>the template stands before the skin</source>
        <translation>das Template steht vor der Haut</translation>
    </message>
    <message>
        <source>templates have holes 1 to 20 mm apart (5 mm is usual)</source>
        <translation>Templates haben Löcher im Abstand von 1 bis 20 mm (5 mm sind üblich)</translation>
    </message>
    <message>
        <source>on the template&apos;s face</source>
        <translation>auf der Vorderseite des Templates</translation>
    </message>
    <message>
        <source>a contact point at least every 0.05 mm: finer spacing only multiplies the work</source>
        <translation>Kontaktpunkte mindestens 0,05 mm auseinander: ein feinerer Abstand vervielfacht nur die Arbeit</translation>
    </message>
    <message>
        <source>% of the target depth per flip of the bevel</source>
        <translation>% der Zieltiefe je Drehung der Fase</translation>
    </message>
    <message>
        <source>bounded work per solve</source>
        <translation>begrenzte Arbeit je Lösung</translation>
    </message>
    <message>
        <source>must be a finite number</source>
        <translation>muss eine endliche Zahl sein</translation>
    </message>
    <message>
        <source>must be &gt; 0 (got %1)</source>
        <translation>muss &gt; 0 sein (eingegeben: %1)</translation>
    </message>
    <message>
        <source>must be &gt;= 0 and smaller than outer_diameter_mm (got %1)</source>
        <translation>muss ≥ 0 und kleiner als outer_diameter_mm sein (eingegeben: %1)</translation>
    </message>
    <message>
        <source>must not exceed needle.length_mm</source>
        <translation>darf needle.length_mm nicht überschreiten</translation>
    </message>
    <message>
        <source>the template must stand before the skin (x &lt;= 0)</source>
        <translation>das Template muss vor der Haut stehen (x ≤ 0)</translation>
    </message>
    <message>
        <source>%1 mm lies behind the needle&apos;s base (%2 mm at the start of an insertion, needle.length_mm %3 mm, plus template.min_arclength_from_base_mm %4 mm): the template would never hold the needle; place it in [%5, 0] mm or set template.enabled to false</source>
        <translation>%1 mm liegt hinter der Basis der Nadel (%2 mm zu Beginn einer Einführung, needle.length_mm %3 mm, plus template.min_arclength_from_base_mm %4 mm): das Template würde die Nadel nie halten; es in [%5, 0] mm setzen oder template.enabled ausschalten</translation>
    </message>
    <message>
        <source>between the base clamp and the tip</source>
        <translation>zwischen der Basisklemme und der Spitze</translation>
    </message>
    <message>
        <source>the bevel&apos;s lateral offset is at most the needle&apos;s outer diameter</source>
        <translation>der seitliche Versatz der Fase ist höchstens der Außendurchmesser der Nadel</translation>
    </message>
    <message>
        <source>must lie in [0, 1]</source>
        <translation>muss in [0, 1] liegen</translation>
    </message>
    <message>
        <source>must lie in (0, 1)</source>
        <translation>muss in (0, 1) liegen</translation>
    </message>
    <message>
        <source>must lie in [lambda_min, 1)</source>
        <translation>muss in [lambda_min, 1) liegen</translation>
    </message>
    <message>
        <source>tissue starts at the skin, x &gt;= 0</source>
        <translation>das Gewebe beginnt an der Haut, x ≥ 0</translation>
    </message>
    <message>
        <source>must be greater than x_start_mm (zero or negative thickness)</source>
        <translation>muss größer als x_start_mm sein (Dicke null oder negativ)</translation>
    </message>
    <message>
        <source>overlaps or precedes the previous layer (layers must be ordered by x and must not overlap)</source>
        <translation>überlappt die vorige Schicht oder liegt vor ihr (Schichten müssen nach x geordnet sein und dürfen sich nicht überlappen)</translation>
    </message>
    <message>
        <source>must be &gt;= 0</source>
        <translation>muss ≥ 0 sein</translation>
    </message>
    <message>
        <source>must be &gt; 0</source>
        <translation>muss &gt; 0 sein</translation>
    </message>
    <message>
        <source>must be 1 to 5</source>
        <translation>muss 1 bis 5 sein</translation>
    </message>
    <message>
        <source>duplicate target id %1</source>
        <translation>doppelte Ziel-ID %1</translation>
    </message>
    <message>
        <source>depth_mm and y_mm must be finite numbers</source>
        <translation>depth_mm und y_mm müssen endliche Zahlen sein</translation>
    </message>
    <message>
        <source>%1 mm lies outside the tissue (tissue spans 0 to %2 mm)</source>
        <translation>%1 mm liegt außerhalb des Gewebes (das Gewebe reicht von 0 bis %2 mm)</translation>
    </message>
    <message>
        <source>empty</source>
        <translation>leer</translation>
    </message>
    <message>
        <source>within 100 mm of the insertion axis: a biopsy template&apos;s grid is about 60 mm across; the small-deflection model adds millimetre deflections to these positions, which far off the axis rounding swallows</source>
        <translation>innerhalb von 100 mm um die Einführachse: das Raster eines Biopsie-Templates misst etwa 60 mm; das Modell kleiner Auslenkungen addiert Auslenkungen im Millimeterbereich zu diesen Positionen, die weit abseits der Achse in Rundungsfehlern untergehen</translation>
    </message>
    <message>
        <source>unknown controller kind &apos;%1&apos; (%2)</source>
        <translation>unbekannte Reglerart „%1“ (%2)</translation>
    </message>
    <message>
        <source>unknown filter &apos;%1&apos; (accepted: %2)</source>
        <translation>unbekannter Filter „%1“ (zulässig: %2)</translation>
    </message>
    <message>
        <source>unknown redundancy resolution &apos;%1&apos; (accepted: %2)</source>
        <translation>unbekannte Redundanzauflösung „%1“ (zulässig: %2)</translation>
    </message>
    <message>
        <source>needs a mechanics-based controller (its model predicts the tissue stretch); &apos;%1&apos; has none</source>
        <translation>braucht einen mechanikbasierten Regler (sein Modell sagt die Gewebedehnung vorher); „%1“ hat keines</translation>
    </message>
    <message>
        <source>at most %1 insertion steps of max_insertion_step_mm (%2 mm)</source>
        <translation>darf höchstens %1 Einführschritte umfassen (mit max_insertion_step_mm: %2 mm)</translation>
    </message>
    <message>
        <source>&apos;%1&apos; is not one of %2</source>
        <translation>„%1“ ist keines von %2</translation>
    </message>
    <message>
        <source>&apos;%1&apos; is given twice</source>
        <translation>„%1“ ist doppelt angegeben</translation>
    </message>
    <message>
        <source>give at least one of %1</source>
        <translation>mindestens eines von %1 angeben</translation>
    </message>
    <message>
        <source>bevel steers only as the needle advances: give insert with it</source>
        <translation>bevel lenkt nur, während die Nadel vorrückt: insert mit angeben</translation>
    </message>
    <message>
        <source>unknown sensor &apos;%1&apos; (accepted: %2; S in mm, K for the slope or per mm of curvature, D a probability)</source>
        <translation>unbekannter Sensor „%1“ (zulässig: %2; S in mm, K für die Steigung oder je mm Krümmung, D eine Wahrscheinlichkeit)</translation>
    </message>
    <message>
        <source>sensor &apos;%1&apos;: %2</source>
        <translation>Sensor „%1“: %2</translation>
    </message>
    <message>
        <source>%1 takes no parameters</source>
        <translation>%1 nimmt keine Parameter</translation>
    </message>
    <message>
        <source>expected %1</source>
        <translation>erwartet: %1</translation>
    </message>
    <message>
        <source>%1 &apos;%2&apos; is not a finite decimal number</source>
        <translation>%1 „%2“ ist keine endliche Dezimalzahl</translation>
    </message>
    <message>
        <source>S must be &gt; 0 mm</source>
        <translation>S muss &gt; 0 mm sein</translation>
    </message>
    <message>
        <source>K must be &gt;= 0</source>
        <translation>K muss ≥ 0 sein</translation>
    </message>
    <message>
        <source>D must lie in [0, 1)</source>
        <translation>D muss in [0, 1) liegen</translation>
    </message>
    <message>
        <source>K must be &gt;= 0 per mm</source>
        <translation>K muss ≥ 0 je mm sein</translation>
    </message>
    <message>
        <source>unknown target sensor &apos;%1&apos; (accepted: %2; S in mm)</source>
        <translation>unbekannter Zielsensor „%1“ (zulässig: %2; S in mm)</translation>
    </message>
    <message>
        <source>target sensor &apos;%1&apos;: %2</source>
        <translation>Zielsensor „%1“: %2</translation>
    </message>
    <message>
        <source>empty variation (give none for no variation)</source>
        <translation>leere Variation (none für keine Variation angeben)</translation>
    </message>
    <message>
        <source>empty item in &apos;%1&apos;</source>
        <translation>leerer Eintrag in „%1“</translation>
    </message>
    <message>
        <source>&apos;%1&apos; is listed twice</source>
        <translation>„%1“ ist doppelt aufgeführt</translation>
    </message>
    <message>
        <source>unknown variation &apos;%1&apos; (accepted: %2)</source>
        <translation>unbekannte Variation „%1“ (zulässig: %2)</translation>
    </message>
    <message>
        <source>&apos;%1&apos;: no layer named &apos;%2&apos; (layers: %3)</source>
        <translation>„%1“: keine Schicht namens „%2“ (Schichten: %3)</translation>
    </message>
    <message>
        <source>&apos;%1&apos;: the coefficient of variation &apos;%2&apos; must be a finite decimal number &gt;= 0</source>
        <translation>„%1“: der Variationskoeffizient „%2“ muss eine endliche Dezimalzahl ≥ 0 sein</translation>
    </message>
    <message>
        <source>&apos;%1&apos;: the standard deviation &apos;%2&apos; must be a finite decimal number &gt;= 0</source>
        <translation>„%1“: die Standardabweichung „%2“ muss eine endliche Dezimalzahl ≥ 0 sein</translation>
    </message>
    <message>
        <source>unknown controller &apos;%1&apos; (accepted: %2)</source>
        <translation>unbekannter Regler „%1“ (zulässig: %2)</translation>
    </message>
    <message>
        <source>tangent every iteration</source>
        <translation>Tangente in jeder Iteration</translation>
    </message>
    <message>
        <source>Refresh Newton&apos;s tangent at every iteration (MODEL.md §6) instead of reusing a fresh one for the next step near convergence (more factorisations, the same equilibria within the tolerance)</source>
        <translation>Die Tangente des Newton-Verfahrens in jeder Iteration erneuern (MODEL.md §6), statt eine frische nahe der Konvergenz für den nächsten Schritt wiederzuverwenden (mehr Faktorisierungen, dieselben Gleichgewichte innerhalb der Toleranz)</translation>
    </message>
    <message>
        <source>tangent reuse below</source>
        <translation>Tangente wiederverwenden unter</translation>
    </message>
    <message>
        <source>× tolerance</source>
        <translation>× Toleranz</translation>
    </message>
    <message>
        <source>A fresh tangent is reused for the next step when its step left ‖R‖∞ at most this × the residual tolerance</source>
        <translation>Eine frische Tangente wird für den nächsten Schritt wiederverwendet, wenn ihr Schritt ‖R‖∞ höchstens bei dies × der Residuumstoleranz ließ</translation>
    </message>
    <message>
        <source>tangent reuse contraction</source>
        <translation>Kontraktion bei wiederverwendeter Tangente</translation>
    </message>
    <message>
        <source>... and kept while each step with it shrinks ‖R‖∞ by this factor or more</source>
        <translation>... und behalten, solange jeder Schritt mit ihr ‖R‖∞ um diesen Faktor oder mehr verkleinert</translation>
    </message>
    <message>
        <source>a reused tangent must still shrink the residual</source>
        <translation>eine wiederverwendete Tangente muss das Residuum noch verkleinern</translation>
    </message>
    <message>
        <source>every node an unknown</source>
        <translation>jeder Knoten unbekannt</translation>
    </message>
    <message>
        <source>Solve for every node of the needle (MODEL.md §6) instead of condensing out the bare needle&apos;s interior nodes, whose cubic is exact (more unknowns, the same discrete system)</source>
        <translation>Für jeden Knoten der Nadel lösen (MODEL.md §6), statt die inneren Knoten der freien Nadel herauszukondensieren, deren kubische Biegelinie exakt ist (mehr Unbekannte, dasselbe diskrete System)</translation>
    </message>
</context>
<context>
    <name>Dialogs</name>
    <message>
        <source>mm</source>
        <translation>mm</translation>
    </message>
    <message>
        <source>px</source>
        <translation>px</translation>
    </message>
    <message>
        <source>×</source>
        <translation>×</translation>
    </message>
    <message>
        <source>Size</source>
        <translation>Größe</translation>
    </message>
    <message>
        <source>Pixels per inch of a PNG (and of a size given in px); SVG and PDF carry the size itself</source>
        <translation>Pixel pro Zoll eines PNG (und einer in px angegebenen Größe); SVG und PDF tragen die Größe selbst</translation>
    </message>
    <message>
        <source>Resolution</source>
        <translation>Auflösung</translation>
    </message>
    <message>
        <source>Type size</source>
        <translation>Schriftgröße</translation>
    </message>
    <message>
        <source>Legend under the chart (every name whole)</source>
        <translation>Legende unter dem Diagramm (jeder Name vollständig)</translation>
    </message>
    <message>
        <source>White background (off: transparent PNG and SVG)</source>
        <translation>Weißer Hintergrund (aus: transparentes PNG und SVG)</translation>
    </message>
    <message>
        <source>Figure</source>
        <translation>Abbildung</translation>
    </message>
    <message>
        <source>PNG %1 × %2 pixels; SVG and PDF %3 × %4 mm</source>
        <translation>PNG %1 × %2 Pixel; SVG und PDF %3 × %4 mm</translation>
    </message>
    <message>
        <source>Width of the image (PNG is written at twice this many pixels for sharp print)</source>
        <translation>Breite des Bildes (PNG wird für scharfen Druck mit doppelt so vielen Pixeln geschrieben)</translation>
    </message>
    <message>
        <source>Width</source>
        <translation>Breite</translation>
    </message>
    <message>
        <source>Height</source>
        <translation>Höhe</translation>
    </message>
    <message>
        <source>%1 already exists. Replace it?</source>
        <translation>%1 existiert bereits. Ersetzen?</translation>
    </message>
</context>
<context>
    <name>FieldWords</name>
    <message>
        <source>layer %1</source>
        <translation>Schicht %1</translation>
    </message>
    <message>
        <source>target %1</source>
        <translation>Ziel %1</translation>
    </message>
    <message>
        <source>must be ≤ %1</source>
        <translation>muss ≤ %1 sein</translation>
    </message>
    <message>
        <source>must be ≥ %1</source>
        <translation>muss ≥ %1 sein</translation>
    </message>
    <message>
        <source>must lie in %1 … %2</source>
        <translation>muss in %1 … %2 liegen</translation>
    </message>
    <message>
        <source>got %1</source>
        <translation>eingegeben: %1</translation>
    </message>
    <message>
        <source>got %1; %2</source>
        <translation>eingegeben: %1; %2</translation>
    </message>
    <message>
        <source>must be a number (got &apos;%1&apos;)</source>
        <translation>muss eine Zahl sein (eingegeben: „%1“)</translation>
    </message>
</context>
<context>
    <name>FigureOptions</name>
    <message>
        <source>resolution %1 DPI: must be in %2–%3</source>
        <translation>Auflösung %1 DPI: muss in %2–%3 liegen</translation>
    </message>
    <message>
        <source>font size %1 pt: must be in %2–%3</source>
        <translation>Schriftgröße %1 pt: muss in %2–%3 liegen</translation>
    </message>
    <message>
        <source>size %1 × %2 mm: each side must be in 20–%3 mm</source>
        <translation>Größe %1 × %2 mm: jede Seite muss in 20–%3 mm liegen</translation>
    </message>
    <message>
        <source>%1 × %2 pixels: too large for one image (at most %3 a side and %4 million; lower the DPI)</source>
        <translation>%1 × %2 Pixel: zu groß für ein Bild (höchstens %3 je Seite und %4 Millionen; die DPI verringern)</translation>
    </message>
</context>
<context>
    <name>Help</name>
    <message>
        <source>&lt;p&gt;&lt;i&gt;%1 (%2 more characters are not shown here; the session keeps them)&lt;/i&gt;&lt;/p&gt;</source>
        <translation>&lt;p&gt;&lt;i&gt;%1 (%2 weitere Zeichen werden hier nicht gezeigt; die Sitzung behält sie)&lt;/i&gt;&lt;/p&gt;</translation>
    </message>
    <message>
        <source>&lt;table cellpadding=&apos;3&apos;&gt;&lt;tr&gt;&lt;td&gt;&lt;b&gt;F10&lt;/b&gt;&lt;/td&gt;&lt;td&gt;Step: one control step&lt;/td&gt;&lt;/tr&gt;&lt;tr&gt;&lt;td&gt;&lt;b&gt;F5&lt;/b&gt;&lt;/td&gt;&lt;td&gt;Run / Pause (toggles)&lt;/td&gt;&lt;/tr&gt;&lt;tr&gt;&lt;td&gt;&lt;b&gt;Shift+F5&lt;/b&gt;&lt;/td&gt;&lt;td&gt;Reset the run (it stays on the charts)&lt;/td&gt;&lt;/tr&gt;&lt;tr&gt;&lt;td&gt;&lt;b&gt;Ctrl+0&lt;/b&gt;&lt;/td&gt;&lt;td&gt;Fit the whole scene in the slice view&lt;/td&gt;&lt;/tr&gt;&lt;tr&gt;&lt;td&gt;&lt;b&gt;Ctrl+E&lt;/b&gt;&lt;/td&gt;&lt;td&gt;Exaggerate lateral distances on and off&lt;/td&gt;&lt;/tr&gt;&lt;tr&gt;&lt;td&gt;&lt;b&gt;Ctrl++ / Ctrl+−&lt;/b&gt;&lt;/td&gt;&lt;td&gt;Zoom the slice view in and out, at the cursor (as the wheel does)&lt;/td&gt;&lt;/tr&gt;&lt;tr&gt;&lt;td&gt;&lt;b&gt;Shift+drag&lt;/b&gt;&lt;/td&gt;&lt;td&gt;Measure a distance on the slice in mm (Escape or a click clears it); right-click the slice to hide its legends&lt;/td&gt;&lt;/tr&gt;&lt;tr&gt;&lt;td&gt;&lt;b&gt;Delete&lt;/b&gt;&lt;/td&gt;&lt;td&gt;Delete the selected target (slice view)&lt;/td&gt;&lt;/tr&gt;&lt;tr&gt;&lt;td&gt;&lt;b&gt;Ctrl+Z / Ctrl+Shift+Z&lt;/b&gt;&lt;/td&gt;&lt;td&gt;Undo / redo an edit&lt;/td&gt;&lt;/tr&gt;&lt;tr&gt;&lt;td&gt;&lt;b&gt;Ctrl+O / Ctrl+S / Ctrl+Shift+S&lt;/b&gt;&lt;/td&gt;&lt;td&gt;Open, save, save session as&lt;/td&gt;&lt;/tr&gt;&lt;tr&gt;&lt;td&gt;&lt;b&gt;Ctrl+Q&lt;/b&gt;&lt;/td&gt;&lt;td&gt;Quit (asks to save first)&lt;/td&gt;&lt;/tr&gt;&lt;/table&gt;&lt;p&gt;Charts: drag a rectangle to zoom, right-click to see all the data, click a legend entry to hide or show its series.&lt;/p&gt;</source>
        <translation>&lt;table cellpadding=&apos;3&apos;&gt;&lt;tr&gt;&lt;td&gt;&lt;b&gt;F10&lt;/b&gt;&lt;/td&gt;&lt;td&gt;Schritt: ein Regelschritt&lt;/td&gt;&lt;/tr&gt;&lt;tr&gt;&lt;td&gt;&lt;b&gt;F5&lt;/b&gt;&lt;/td&gt;&lt;td&gt;Start / Pause (umschalten)&lt;/td&gt;&lt;/tr&gt;&lt;tr&gt;&lt;td&gt;&lt;b&gt;Umschalt+F5&lt;/b&gt;&lt;/td&gt;&lt;td&gt;Lauf zurücksetzen (er bleibt in den Diagrammen)&lt;/td&gt;&lt;/tr&gt;&lt;tr&gt;&lt;td&gt;&lt;b&gt;Strg+0&lt;/b&gt;&lt;/td&gt;&lt;td&gt;Ganze Szene in die Schnittansicht einpassen&lt;/td&gt;&lt;/tr&gt;&lt;tr&gt;&lt;td&gt;&lt;b&gt;Strg+E&lt;/b&gt;&lt;/td&gt;&lt;td&gt;Überhöhung seitlicher Abstände ein und aus&lt;/td&gt;&lt;/tr&gt;&lt;tr&gt;&lt;td&gt;&lt;b&gt;Strg++ / Strg+−&lt;/b&gt;&lt;/td&gt;&lt;td&gt;Schnittansicht am Mauszeiger vergrößern und verkleinern (wie das Mausrad)&lt;/td&gt;&lt;/tr&gt;&lt;tr&gt;&lt;td&gt;&lt;b&gt;Umschalt+Ziehen&lt;/b&gt;&lt;/td&gt;&lt;td&gt;Einen Abstand auf dem Schnitt in mm messen (Escape oder ein Klick löscht ihn); Rechtsklick auf den Schnitt blendet seine Legenden aus&lt;/td&gt;&lt;/tr&gt;&lt;tr&gt;&lt;td&gt;&lt;b&gt;Entf&lt;/b&gt;&lt;/td&gt;&lt;td&gt;Das ausgewählte Ziel löschen (Schnittansicht)&lt;/td&gt;&lt;/tr&gt;&lt;tr&gt;&lt;td&gt;&lt;b&gt;Strg+Z / Strg+Umschalt+Z&lt;/b&gt;&lt;/td&gt;&lt;td&gt;Eine Änderung rückgängig machen / wiederherstellen&lt;/td&gt;&lt;/tr&gt;&lt;tr&gt;&lt;td&gt;&lt;b&gt;Strg+O / Strg+S / Strg+Umschalt+S&lt;/b&gt;&lt;/td&gt;&lt;td&gt;Öffnen, speichern, Sitzung speichern unter&lt;/td&gt;&lt;/tr&gt;&lt;tr&gt;&lt;td&gt;&lt;b&gt;Strg+Q&lt;/b&gt;&lt;/td&gt;&lt;td&gt;Beenden (fragt vorher nach dem Speichern)&lt;/td&gt;&lt;/tr&gt;&lt;/table&gt;&lt;p&gt;Diagramme: ein Rechteck aufziehen zum Vergrößern, Rechtsklick zeigt alle Daten, ein Klick auf einen Legendeneintrag blendet seine Reihe aus oder ein.&lt;/p&gt;</translation>
    </message>
    <message>
        <source>&lt;h3&gt;NeedleLab %1&lt;/h3&gt;&lt;p&gt;Simulation and steering of bevel-tip biopsy needles through a movable template into layered tissue.&lt;/p&gt;&lt;p&gt;The model and controllers follow Y. Wang, L. Al-Zogbi, J. Liu, L. Shepard, A. Ghazi, J. Tokuda, S. Leonard, A. Krieger and I. Iordachita, &lt;i&gt;Shape Manipulation of Bevel-Tip Needles for Prostate Biopsy Procedures: A Comparison of Two Resolved-Rate Controllers&lt;/i&gt;.&lt;/p&gt;&lt;p&gt;Built with Qt %2 (running %3) and Eigen %4.%5.%6.&lt;/p&gt;&lt;p&gt;Licence: none chosen yet by the project (there is no LICENSE file); ask the NeedleLab team before redistributing.&lt;/p&gt;</source>
        <translation>&lt;h3&gt;NeedleLab %1&lt;/h3&gt;&lt;p&gt;Simulation und Steuerung von Biopsienadeln mit Fasenspitze durch ein bewegliches Template in geschichtetes Gewebe.&lt;/p&gt;&lt;p&gt;Modell und Regler folgen Y. Wang, L. Al-Zogbi, J. Liu, L. Shepard, A. Ghazi, J. Tokuda, S. Leonard, A. Krieger und I. Iordachita, &lt;i&gt;Shape Manipulation of Bevel-Tip Needles for Prostate Biopsy Procedures: A Comparison of Two Resolved-Rate Controllers&lt;/i&gt;.&lt;/p&gt;&lt;p&gt;Erstellt mit Qt %2 (läuft mit %3) und Eigen %4.%5.%6.&lt;/p&gt;&lt;p&gt;Lizenz: vom Projekt noch keine gewählt (es gibt keine LICENSE-Datei); vor einer Weitergabe das NeedleLab-Team fragen.&lt;/p&gt;</translation>
    </message>
</context>
<context>
    <name>PanelFactory</name>
    <message>
        <source>Targets</source>
        <translation>Ziele</translation>
    </message>
    <message>
        <source>Phantom</source>
        <translation>Phantom</translation>
    </message>
    <message>
        <source>Controller</source>
        <translation>Regler</translation>
    </message>
    <message>
        <source>Charts</source>
        <translation>Diagramme</translation>
    </message>
    <message>
        <source>Study</source>
        <translation>Studie</translation>
    </message>
    <message>
        <source>Paper study</source>
        <translation>Studie aus dem Artikel</translation>
    </message>
    <message>
        <source>Robustness (Monte Carlo)</source>
        <translation>Robustheit (Monte Carlo)</translation>
    </message>
    <message>
        <source>Notes</source>
        <translation>Notizen</translation>
    </message>
    <message>
        <source>What this session is about</source>
        <translation>Worum es in dieser Sitzung geht</translation>
    </message>
</context>
<context>
    <name>PlanReport</name>
    <message>
        <source>the controller&apos;s defaults</source>
        <translation>die Vorgaben des Reglers</translation>
    </message>
    <message>
        <source>Biopsy plan: %1</source>
        <translation>Biopsieplan: %1</translation>
    </message>
    <message>
        <source>Phantom or session file: &lt;b&gt;%1&lt;/b&gt;&lt;br&gt;Date: %2 · NeedleLab %3 · controller: %4 (%5) · organ-at-risk margin %6 mm&lt;br&gt;Controller settings: %7 · sensor %8 · filter %9</source>
        <translation>Phantom- oder Sitzungsdatei: &lt;b&gt;%1&lt;/b&gt;&lt;br&gt;Datum: %2 · NeedleLab %3 · Regler: %4 (%5) · Sicherheitsabstand zu Risikoorganen %6 mm&lt;br&gt;Reglereinstellungen: %7 · Sensor %8 · Filter %9</translation>
    </message>
    <message>
        <source>&lt;b&gt;Every figure in this report comes from a simulation&lt;/b&gt; of the phantom&apos;s needle and tissue model (NeedleLab). None is a measurement, and none is a clinical prediction for a patient.</source>
        <translation>&lt;b&gt;Jeder Wert in diesem Bericht stammt aus einer Simulation&lt;/b&gt; des Nadel- und Gewebemodells des Phantoms (NeedleLab). Keiner ist eine Messung, und keiner ist eine klinische Vorhersage für einen Patienten.</translation>
    </message>
    <message>
        <source>The slice image is not shown:</source>
        <translation>Das Schnittbild wird nicht gezeigt:</translation>
    </message>
    <message>
        <source>target</source>
        <translation>Ziel</translation>
    </message>
    <message>
        <source>depth&lt;br&gt;[mm]</source>
        <translation>Tiefe&lt;br&gt;[mm]</translation>
    </message>
    <message>
        <source>lateral&lt;br&gt;y [mm]</source>
        <translation>seitlich&lt;br&gt;y [mm]</translation>
    </message>
    <message>
        <source>template&lt;br&gt;hole</source>
        <translation>Template-&lt;br&gt;Loch</translation>
    </message>
    <message>
        <source>entry&lt;br&gt;[mm]</source>
        <translation>Eintritt&lt;br&gt;[mm]</translation>
    </message>
    <message>
        <source>straight&lt;br&gt;error&lt;br&gt;[mm]</source>
        <translation>Fehler&lt;br&gt;gerade&lt;br&gt;[mm]</translation>
    </message>
    <message>
        <source>straight&lt;br&gt;deflection&lt;br&gt;[mm]</source>
        <translation>Auslenkung&lt;br&gt;gerade&lt;br&gt;[mm]</translation>
    </message>
    <message>
        <source>error&lt;br&gt;unsteered&lt;br&gt;[mm]</source>
        <translation>Fehler&lt;br&gt;ungesteuert&lt;br&gt;[mm]</translation>
    </message>
    <message>
        <source>path following</source>
        <translation>Pfadverfolgung</translation>
    </message>
    <message>
        <source>point stabilisation</source>
        <translation>Punktstabilisierung</translation>
    </message>
    <message>
        <source>warnings</source>
        <translation>Warnungen</translation>
    </message>
    <message>
        <source>P base / template [%]</source>
        <translation>P Basis / Template [%]</translation>
    </message>
    <message>
        <source>min λ</source>
        <translation>min. λ</translation>
    </message>
    <message>
        <source>steps</source>
        <translation>Schritte</translation>
    </message>
    <message>
        <source>P: the largest lateral travel of the needle base and of the template over the run, as a percentage of the target depth. min λ: the smallest tissue stretch along the needle (1: uncompressed; below the phantom&apos;s warning level the tissue is over-compressed). Template hole: rows by their offset from the template&apos;s reference row, with the entry&apos;s offset from the hole centre when the plan falls between holes. Straight error: how far the straight insertion from the entry passes from the target at its depth (0 for a free entry; through a hole, the part of the free entry&apos;s offset the hole cannot give, which steering must correct). Tip error without steering: the planned straight insertion in the model.</source>
        <translation>P: der größte seitliche Weg der Nadelbasis und des Templates über den Lauf, in Prozent der Zieltiefe. min. λ: die kleinste Gewebedehnung entlang der Nadel (1: ungestaucht; unter der Warnschwelle des Phantoms ist das Gewebe zu stark gestaucht). Template-Loch: Reihen nach ihrem Versatz von der Referenzreihe des Templates, mit dem Versatz des Eintritts von der Lochmitte, wenn der Plan zwischen Löcher fällt. Fehler gerade: wie weit die gerade Einführung vom Eintritt aus in der Tiefe des Ziels an diesem vorbeiführt (0 bei freiem Eintritt; durch ein Loch der Teil des Versatzes des freien Eintritts, den das Loch nicht liefern kann und den die Steuerung korrigieren muss). Fehler der Spitze ohne Steuerung: die geplante gerade Einführung im Modell.</translation>
    </message>
    <message>
        <source>Entry: &lt;b&gt;%1&lt;/b&gt;.</source>
        <translation>Eintritt: &lt;b&gt;%1&lt;/b&gt;.</translation>
    </message>
    <message>
        <source>through the template hole nearest to the free entry</source>
        <translation>durch das Template-Loch, das dem freien Eintritt am nächsten liegt</translation>
    </message>
    <message>
        <source>free (the offset that makes the straight insertion hit)</source>
        <translation>frei (der Versatz, mit dem die gerade Einführung trifft)</translation>
    </message>
    <message>
        <source>the PDF could not be made in memory</source>
        <translation>das PDF konnte nicht im Speicher erstellt werden</translation>
    </message>
    <message>
        <source>page %1 of %2</source>
        <translation>Seite %1 von %2</translation>
    </message>
    <message>
        <source>the PDF could not be made</source>
        <translation>das PDF konnte nicht erstellt werden</translation>
    </message>
</context>
<context>
    <name>QtChartsPlot</name>
    <message>
        <source>: the legend&apos;s %1 entries need %2 of the figure&apos;s %3 mm height; make the figure taller, the type smaller, or leave the legend out</source>
        <translation>: die %1 Einträge der Legende brauchen %2 der %3 mm Höhe der Abbildung; die Abbildung höher oder die Schrift kleiner machen oder die Legende weglassen</translation>
    </message>
</context>
<context>
    <name>RunCharts</name>
    <message>
        <source>lateral step regulated</source>
        <translation>seitlicher Schritt begrenzt</translation>
    </message>
    <message>
        <source>insertion clipped</source>
        <translation>Vorschub gekappt</translation>
    </message>
    <message>
        <source>workspace limit</source>
        <translation>Arbeitsraumgrenze</translation>
    </message>
    <message>
        <source>damped (cond bound)</source>
        <translation>gedämpft (cond-Schranke)</translation>
    </message>
    <message>
        <source>base budget</source>
        <translation>Basisbudget</translation>
    </message>
    <message>
        <source>template budget</source>
        <translation>Template-Budget</translation>
    </message>
    <message>
        <source>stretch limit</source>
        <translation>Dehnungsgrenze</translation>
    </message>
    <message>
        <source>depth x [mm]</source>
        <translation>Tiefe x [mm]</translation>
    </message>
    <message>
        <source>tip y [mm]</source>
        <translation>Spitze y [mm]</translation>
    </message>
    <message>
        <source>step</source>
        <translation>Schritt</translation>
    </message>
    <message>
        <source>lateral y [mm]</source>
        <translation>seitlich y [mm]</translation>
    </message>
    <message>
        <source>y − y_d [mm]</source>
        <translation>y − y_d [mm]</translation>
    </message>
    <message>
        <source>log₁₀ cond(J)</source>
        <translation>log₁₀ cond(J)</translation>
    </message>
    <message>
        <source>row: run · limit</source>
        <translation>Zeile: Lauf · Grenze</translation>
    </message>
    <message>
        <source>Tip deflection against depth</source>
        <translation>Auslenkung der Spitze über der Tiefe</translation>
    </message>
    <message>
        <source>Base and template lateral position</source>
        <translation>Seitliche Position von Basis und Template</translation>
    </message>
    <message>
        <source>Lateral error against depth</source>
        <translation>Seitlicher Fehler über der Tiefe</translation>
    </message>
    <message>
        <source>Conditioning of J</source>
        <translation>Kondition von J</translation>
    </message>
    <message>
        <source>Limits that acted (a mark per step)</source>
        <translation>Wirksame Grenzen (eine Marke je Schritt)</translation>
    </message>
    <message>
        <source>measured</source>
        <translation>gemessen</translation>
    </message>
    <message>
        <source>estimate</source>
        <translation>Schätzung</translation>
    </message>
    <message>
        <source>bevel turned</source>
        <translation>Fase gedreht</translation>
    </message>
    <message>
        <source>predicted</source>
        <translation>vorhergesagt</translation>
    </message>
    <message>
        <source>goal</source>
        <translation>Ziel</translation>
    </message>
    <message>
        <source>planned path</source>
        <translation>geplanter Pfad</translation>
    </message>
    <message>
        <source>aim, moved with the tissue</source>
        <translation>Zielpunkt, mit dem Gewebe bewegt</translation>
    </message>
    <message>
        <source>base</source>
        <translation>Basis</translation>
    </message>
    <message>
        <source>template</source>
        <translation>Template</translation>
    </message>
    <message>
        <source>cond(J)</source>
        <translation>cond(J)</translation>
    </message>
</context>
<context>
    <name>ScenarioMenu</name>
    <message>
        <source>Open &amp;scenario</source>
        <translation>S&amp;zenario öffnen</translation>
    </message>
    <message>
        <source>(no scenarios found)</source>
        <translation>(keine Szenarien gefunden)</translation>
    </message>
</context>
<context>
    <name>SliceImage</name>
    <message>
        <source>%1: no such file</source>
        <translation>%1: keine solche Datei</translation>
    </message>
    <message>
        <source>%1: frame %2 asked for, but a PNG or JPEG has only frame 0</source>
        <translation>%1: Einzelbild %2 verlangt, aber ein PNG oder JPEG hat nur Einzelbild 0</translation>
    </message>
    <message>
        <source>%1: cannot read the image (%2)</source>
        <translation>%1: das Bild kann nicht gelesen werden (%2)</translation>
    </message>
</context>
<context>
    <name>needlelab::ui::CalibrateDialog</name>
    <message>
        <source>Calibrate phantom to measurements</source>
        <translation>Phantom an Messungen kalibrieren</translation>
    </message>
    <message>
        <source>Browse…</source>
        <translation>Durchsuchen…</translation>
    </message>
    <message>
        <source>Measurements (CSV)</source>
        <translation>Messungen (CSV)</translation>
    </message>
    <message>
        <source>bevel, mu-scale, mu:LAYER, alpha:LAYER</source>
        <translation>bevel, mu-scale, mu:SCHICHT, alpha:SCHICHT</translation>
    </message>
    <message>
        <source>Fit</source>
        <translation>Anpassen</translation>
    </message>
    <message>
        <source>squared (least squares), huber:S or cauchy:S with S in mm: measurements off by more than S count less, so that an outlier does not pull the fit</source>
        <translation>squared (kleinste Quadrate), huber:S oder cauchy:S mit S in mm: Messungen, die um mehr als S abweichen, zählen weniger, damit ein Ausreißer die Anpassung nicht verzieht</translation>
    </message>
    <message>
        <source>Loss</source>
        <translation>Verlustfunktion</translation>
    </message>
    <message>
        <source>Cancel</source>
        <translation>Abbrechen</translation>
    </message>
    <message>
        <source>Apply to phantom</source>
        <translation>Auf das Phantom anwenden</translation>
    </message>
    <message>
        <source>Measurements</source>
        <translation>Messungen</translation>
    </message>
    <message>
        <source>calibrate: %1</source>
        <translation>kalibrieren: %1</translation>
    </message>
    <message>
        <source>cannot fit: %1</source>
        <translation>Anpassung nicht möglich: %1</translation>
    </message>
    <message>
        <source>fitting…</source>
        <translation>passe an…</translation>
    </message>
    <message>
        <source>iteration %1, residual RMS %2 mm</source>
        <translation>Iteration %1, Residuum (RMS) %2 mm</translation>
    </message>
    <message>
        <source>fit failed: %1</source>
        <translation>Anpassung fehlgeschlagen: %1</translation>
    </message>
    <message>
        <source>: residual RMS %1 → %2 mm</source>
        <translation>: Residuum (RMS) %1 → %2 mm</translation>
    </message>
</context>
<context>
    <name>needlelab::ui::ChartsPanel</name>
    <message>
        <source>Tip</source>
        <translation>Spitze</translation>
    </message>
    <message>
        <source>Inputs</source>
        <translation>Stellgrößen</translation>
    </message>
    <message>
        <source>Lateral error</source>
        <translation>Seitlicher Fehler</translation>
    </message>
    <message>
        <source>cond(J)</source>
        <translation>cond(J)</translation>
    </message>
    <message>
        <source>Limits</source>
        <translation>Grenzen</translation>
    </message>
    <message>
        <source>Tip deflection against depth: true tip, measurements, estimate, plan</source>
        <translation>Auslenkung der Spitze über der Tiefe: wahre Spitze, Messungen, Schätzung, Plan</translation>
    </message>
    <message>
        <source>Base (blue, solid) and template (orange, dashed) against step</source>
        <translation>Basis (blau, durchgezogen) und Template (orange, gestrichelt) über dem Schritt</translation>
    </message>
    <message>
        <source>Lateral error y − y_d against depth</source>
        <translation>Seitlicher Fehler y − y_d über der Tiefe</translation>
    </message>
    <message>
        <source>log₁₀ cond(J) per step</source>
        <translation>log₁₀ cond(J) je Schritt</translation>
    </message>
    <message>
        <source>The steps in which a limit acted: a row per run and limit</source>
        <translation>Die Schritte, in denen eine Grenze wirkte: eine Zeile je Lauf und Grenze</translation>
    </message>
</context>
<context>
    <name>needlelab::ui::ControllerPanel</name>
    <message>
        <source>%1%2
Range %3 to %4</source>
        <translation>%1%2
Bereich %3 bis %4</translation>
    </message>
    <message>
        <source>point stabilisation</source>
        <translation>Punktstabilisierung</translation>
    </message>
    <message>
        <source>path following</source>
        <translation>Pfadverfolgung</translation>
    </message>
    <message>
        <source>Point stabilisation: only the target is given. Path following: the planned straight insertion&apos;s path, one waypoint per mm</source>
        <translation>Punktstabilisierung: nur das Ziel ist vorgegeben. Pfadverfolgung: der Pfad der geplanten geraden Einführung, ein Wegpunkt je mm</translation>
    </message>
    <message>
        <source>Task</source>
        <translation>Aufgabe</translation>
    </message>
    <message>
        <source>Which controller steers.</source>
        <translation>Welcher Regler steuert.</translation>
    </message>
    <message>
        <source>Controller</source>
        <translation>Regler</translation>
    </message>
    <message>
        <source>Step</source>
        <translation>Schritt</translation>
    </message>
    <message>
        <source>Run</source>
        <translation>Start</translation>
    </message>
    <message>
        <source>Pause</source>
        <translation>Pause</translation>
    </message>
    <message>
        <source>Reset</source>
        <translation>Zurücksetzen</translation>
    </message>
    <message>
        <source>One control step (F10)</source>
        <translation>Ein Regelschritt (F10)</translation>
    </message>
    <message>
        <source>Step until the run ends (F5; F5 again pauses)</source>
        <translation>Schritte, bis der Lauf endet (F5; erneut F5 pausiert)</translation>
    </message>
    <message>
        <source>Stop stepping; the run can go on (F5)</source>
        <translation>Schritte anhalten; der Lauf kann weitergehen (F5)</translation>
    </message>
    <message>
        <source>Back to the start; the run is kept on the charts for comparison (Shift+F5)</source>
        <translation>Zurück zum Anfang; der Lauf bleibt zum Vergleich in den Diagrammen (Umschalt+F5)</translation>
    </message>
    <message>
        <source>idle</source>
        <translation>bereit</translation>
    </message>
    <message>
        <source>idle (no step yet), running, paused, or finished with the reason</source>
        <translation>bereit (noch kein Schritt), läuft, pausiert oder beendet mit dem Grund</translation>
    </message>
    <message>
        <source>Jacobians</source>
        <translation>Jacobi-Matrizen</translation>
    </message>
    <message>
        <source>The J the controller used, its data-driven estimate and the nominal model&apos;s J, one under another</source>
        <translation>Das vom Regler verwendete J, seine datengetriebene Schätzung und das J des Nominalmodells, untereinander</translation>
    </message>
    <message>
        <source>Settings</source>
        <translation>Einstellungen</translation>
    </message>
    <message>
        <source>More settings</source>
        <translation>Weitere Einstellungen</translation>
    </message>
    <message>
        <source>Inputs, outputs and constraints</source>
        <translation>Stellgrößen, Ausgänge und Beschränkungen</translation>
    </message>
    <message>
        <source>Pause between steps while running (0: as fast as the simulation goes)</source>
        <translation>Pause zwischen den Schritten während des Laufs (0: so schnell die Simulation kann)</translation>
    </message>
    <message>
        <source>Run speed</source>
        <translation>Laufgeschwindigkeit</translation>
    </message>
    <message>
        <source>Clear kept runs</source>
        <translation>Behaltene Läufe entfernen</translation>
    </message>
    <message>
        <source>Remove the kept runs from the charts and the session (undo with Ctrl+Z)</source>
        <translation>Die behaltenen Läufe aus den Diagrammen und der Sitzung entfernen (rückgängig mit Strg+Z)</translation>
    </message>
    <message>
        <source>set task</source>
        <translation>Aufgabe setzen</translation>
    </message>
    <message>
        <source>set controller</source>
        <translation>Regler setzen</translation>
    </message>
    <message>
        <source>finished after %1 steps: %2</source>
        <translation>beendet nach %1 Schritten: %2</translation>
    </message>
    <message>
        <source>running (step %1)</source>
        <translation>läuft (Schritt %1)</translation>
    </message>
    <message>
        <source>paused at step %1</source>
        <translation>pausiert bei Schritt %1</translation>
    </message>
    <message>
        <source>idle: Step (F10) or Run (F5)</source>
        <translation>bereit: Schritt (F10) oder Start (F5)</translation>
    </message>
    <message>
        <source>set %1</source>
        <translation>%1 setzen</translation>
    </message>
    <message>
        <source>%1, the tip&apos;s %2
%3</source>
        <translation>%1, %2 der Spitze
%3</translation>
    </message>
</context>
<context>
    <name>needlelab::ui::Document</name>
    <message>
        <source>clear kept runs</source>
        <translation>behaltene Läufe entfernen</translation>
    </message>
    <message>
        <source>%1 refused: %2</source>
        <translation>%1 abgelehnt: %2</translation>
    </message>
    <message>
        <source>no target added: x = %1 mm is outside the tissue (refused)</source>
        <translation>kein Ziel hinzugefügt: x = %1 mm liegt außerhalb des Gewebes (abgelehnt)</translation>
    </message>
    <message>
        <source> — outside the %1</source>
        <translation> — außerhalb von %1</translation>
    </message>
    <message>
        <source>add target %1</source>
        <translation>Ziel %1 hinzufügen</translation>
    </message>
    <message>
        <source>added target %1 at depth %2 mm, y %3 mm%4</source>
        <translation>Ziel %1 in Tiefe %2 mm, y %3 mm hinzugefügt%4</translation>
    </message>
    <message>
        <source>target %1 not moved: x = %2 mm is outside the tissue</source>
        <translation>Ziel %1 nicht verschoben: x = %2 mm liegt außerhalb des Gewebes</translation>
    </message>
    <message>
        <source>move target %1</source>
        <translation>Ziel %1 verschieben</translation>
    </message>
    <message>
        <source>rename target %1</source>
        <translation>Ziel %1 umbenennen</translation>
    </message>
    <message>
        <source>no target selected</source>
        <translation>kein Ziel ausgewählt</translation>
    </message>
    <message>
        <source>delete target %1</source>
        <translation>Ziel %1 löschen</translation>
    </message>
    <message>
        <source>deleted target %1</source>
        <translation>Ziel %1 gelöscht</translation>
    </message>
</context>
<context>
    <name>needlelab::ui::ExportService</name>
    <message>
        <source>Export charts (the name of the tip chart; the others follow)</source>
        <translation>Diagramme exportieren (der Name des Spitzen-Diagramms; die anderen folgen)</translation>
    </message>
    <message>
        <source>Export charts: the figure</source>
        <translation>Diagramme exportieren: die Abbildung</translation>
    </message>
    <message>
        <source>Export charts</source>
        <translation>Diagramme exportieren</translation>
    </message>
    <message>
        <source>%1. Replace them?</source>
        <translation>%1. Ersetzen?</translation>
    </message>
    <message>
        <source>charts written to %1 in %2</source>
        <translation>Diagramme geschrieben: %1 in %2</translation>
    </message>
    <message>
        <source>charts not exported: %1</source>
        <translation>Diagramme nicht exportiert: %1</translation>
    </message>
    <message>
        <source>a plan report is being made: wait for it or cancel it</source>
        <translation>ein Planbericht wird erstellt: darauf warten oder ihn abbrechen</translation>
    </message>
    <message>
        <source>Export plan report</source>
        <translation>Planbericht exportieren</translation>
    </message>
    <message>
        <source>%1 already exists beside the report. Replace it?</source>
        <translation>%1 existiert bereits neben dem Bericht. Ersetzen?</translation>
    </message>
    <message>
        <source>plan report not written: %1 kept</source>
        <translation>Planbericht nicht geschrieben: %1 behalten</translation>
    </message>
    <message>
        <source>Cancel</source>
        <translation>Abbrechen</translation>
    </message>
    <message>
        <source>Simulating the plan report: %1 of %2 plans and runs</source>
        <translation>Simuliere den Planbericht: %1 von %2 Plänen und Läufen</translation>
    </message>
    <message>
        <source>Simulating the plan report…</source>
        <translation>Simuliere den Planbericht…</translation>
    </message>
    <message>
        <source>plan report cancelled: nothing written</source>
        <translation>Planbericht abgebrochen: nichts geschrieben</translation>
    </message>
    <message>
        <source>plan report: %1</source>
        <translation>Planbericht: %1</translation>
    </message>
    <message>
        <source>plan report written to %1 and %2</source>
        <translation>Planbericht geschrieben nach %1 und %2</translation>
    </message>
    <message>
        <source>no run to export: select a target first</source>
        <translation>kein Lauf zu exportieren: zuerst ein Ziel auswählen</translation>
    </message>
    <message>
        <source>no study to export: run it first (Run ▸ Run the biopsy-target study)</source>
        <translation>keine Studie zu exportieren: zuerst ausführen (Lauf ▸ Biopsie-Ziel-Studie ausführen)</translation>
    </message>
    <message>
        <source>no runs to export: select a target first</source>
        <translation>keine Läufe zu exportieren: zuerst ein Ziel auswählen</translation>
    </message>
    <message>
        <source>no runs to export: step or run a controller first</source>
        <translation>keine Läufe zu exportieren: zuerst einen Regler schrittweise oder ganz laufen lassen</translation>
    </message>
    <message>
        <source>Export slice</source>
        <translation>Schnitt exportieren</translation>
    </message>
    <message>
        <source>Slice image size</source>
        <translation>Größe des Schnittbilds</translation>
    </message>
    <message>
        <source>Export</source>
        <translation>Exportieren</translation>
    </message>
    <message>
        <source>slice written to %1</source>
        <translation>Schnitt geschrieben nach %1</translation>
    </message>
    <message>
        <source>%1 written to %2</source>
        <translation>%1 geschrieben nach %2</translation>
    </message>
    <message>
        <source>Export run</source>
        <translation>Lauf exportieren</translation>
    </message>
    <message>
        <source>run data</source>
        <translation>Laufdaten</translation>
    </message>
    <message>
        <source>Export study table</source>
        <translation>Studientabelle exportieren</translation>
    </message>
    <message>
        <source>study table</source>
        <translation>Studientabelle</translation>
    </message>
    <message>
        <source>Export overlaid runs</source>
        <translation>Überlagerte Läufe exportieren</translation>
    </message>
    <message>
        <source>overlaid runs</source>
        <translation>überlagerte Läufe</translation>
    </message>
    <message>
        <source>the session keeps the study&apos;s table, not its runs: run the study again to export it (Run ▸ Run the biopsy-target study)</source>
        <translation>die Sitzung bewahrt die Tabelle der Studie, nicht ihre Läufe: die Studie erneut ausführen, um sie zu exportieren (Lauf ▸ Biopsie-Ziel-Studie ausführen)</translation>
    </message>
</context>
<context>
    <name>needlelab::ui::IgtlServerDialog</name>
    <message>
        <source>OpenIGTLink server</source>
        <translation>OpenIGTLink-Server</translation>
    </message>
    <message>
        <source>TCP port on 127.0.0.1 (18944 is 3D Slicer&apos;s default; 0: any free port)</source>
        <translation>TCP-Port auf 127.0.0.1 (18944 ist die Vorgabe von 3D Slicer; 0: ein beliebiger freier Port)</translation>
    </message>
    <message>
        <source>Port</source>
        <translation>Port</translation>
    </message>
    <message>
        <source>stream what the window shows</source>
        <translation>senden, was das Fenster zeigt</translation>
    </message>
    <message>
        <source>hardware in the loop (needlelab serve --mode loop)</source>
        <translation>Hardware in the Loop (needlelab serve --mode loop)</translation>
    </message>
    <message>
        <source>Hardware in the loop runs from the command line: needlelab serve --mode loop</source>
        <translation>Hardware in the Loop läuft über die Kommandozeile: needlelab serve --mode loop</translation>
    </message>
    <message>
        <source>Mode</source>
        <translation>Modus</translation>
    </message>
    <message>
        <source>Status</source>
        <translation>Status</translation>
    </message>
    <message>
        <source>Start</source>
        <translation>Starten</translation>
    </message>
    <message>
        <source>3D Slicer: OpenIGTLinkIF → add a Client connector to localhost and this port, Active. Devices: NeedleTip, NeedleBase, Template, NeedleShape, Targets, Status (docs/OPENIGTLINK.md).</source>
        <translation>3D Slicer: OpenIGTLinkIF → einen Client-Connector zu localhost und diesem Port hinzufügen, Active. Geräte: NeedleTip, NeedleBase, Template, NeedleShape, Targets, Status (docs/OPENIGTLINK.md).</translation>
    </message>
    <message>
        <source>cannot listen: %1</source>
        <translation>kann nicht lauschen: %1</translation>
    </message>
    <message>
        <source>stopped</source>
        <translation>gestoppt</translation>
    </message>
    <message>
        <source>streaming to %1 (%2 frames)</source>
        <translation>sende an %1 (%2 Frames)</translation>
    </message>
    <message>
        <source>listening on 127.0.0.1:%1, no client</source>
        <translation>lausche auf 127.0.0.1:%1, kein Client</translation>
    </message>
    <message>
        <source> (last: %1)</source>
        <translation> (zuletzt: %1)</translation>
    </message>
    <message>
        <source>Stop</source>
        <translation>Stoppen</translation>
    </message>
</context>
<context>
    <name>needlelab::ui::LegendWidget</name>
    <message>
        <source> (hidden: click to show)</source>
        <translation> (ausgeblendet: zum Zeigen klicken)</translation>
    </message>
    <message>
        <source> (click to hide)</source>
        <translation> (zum Ausblenden klicken)</translation>
    </message>
</context>
<context>
    <name>needlelab::ui::MainWindow</name>
    <message>
        <source>&amp;File</source>
        <translation>&amp;Datei</translation>
    </message>
    <message>
        <source>&amp;New session</source>
        <translation>&amp;Neue Sitzung</translation>
    </message>
    <message>
        <source>Open &amp;phantom…</source>
        <translation>&amp;Phantom öffnen…</translation>
    </message>
    <message>
        <source>Open a scenario</source>
        <translation>Ein Szenario öffnen</translation>
    </message>
    <message>
        <source>Open scenario</source>
        <translation>Szenario öffnen</translation>
    </message>
    <message>
        <source>&amp;Open session…</source>
        <translation>Sitzung ö&amp;ffnen…</translation>
    </message>
    <message>
        <source>Open &amp;recent</source>
        <translation>&amp;Zuletzt geöffnet</translation>
    </message>
    <message>
        <source>&amp;Save session</source>
        <translation>Sitzung &amp;speichern</translation>
    </message>
    <message>
        <source>Save session &amp;as…</source>
        <translation>Sitzung speichern &amp;unter…</translation>
    </message>
    <message>
        <source>Export &amp;charts (PNG, SVG, PDF)…</source>
        <translation>Dia&amp;gramme exportieren (PNG, SVG, PDF)…</translation>
    </message>
    <message>
        <source>Export run &amp;data (CSV)…</source>
        <translation>Lauf&amp;daten exportieren (CSV)…</translation>
    </message>
    <message>
        <source>&amp;Import slice image (PNG, JPEG, DICOM)…</source>
        <translation>Schnittbild &amp;importieren (PNG, JPEG, DICOM)…</translation>
    </message>
    <message>
        <source>Export plan &amp;report (PDF, CSV)…</source>
        <translation>Plan&amp;bericht exportieren (PDF, CSV)…</translation>
    </message>
    <message>
        <source>Export s&amp;lice view (PNG, SVG, PDF)…</source>
        <translation>Schnitt&amp;ansicht exportieren (PNG, SVG, PDF)…</translation>
    </message>
    <message>
        <source>Export the s&amp;tudy table (CSV)…</source>
        <translation>S&amp;tudientabelle exportieren (CSV)…</translation>
    </message>
    <message>
        <source>Export the &amp;overlaid runs (CSV)…</source>
        <translation>Überlagerte &amp;Läufe exportieren (CSV)…</translation>
    </message>
    <message>
        <source>&amp;Quit</source>
        <translation>&amp;Beenden</translation>
    </message>
    <message>
        <source>&amp;Edit</source>
        <translation>&amp;Bearbeiten</translation>
    </message>
    <message>
        <source>&amp;Undo</source>
        <translation>&amp;Rückgängig</translation>
    </message>
    <message>
        <source>&amp;Redo</source>
        <translation>&amp;Wiederherstellen</translation>
    </message>
    <message>
        <source>&amp;Delete target</source>
        <translation>Ziel &amp;löschen</translation>
    </message>
    <message>
        <source>no target is selected: nothing to delete</source>
        <translation>kein Ziel ausgewählt: nichts zu löschen</translation>
    </message>
    <message>
        <source>undone: %1</source>
        <translation>rückgängig gemacht: %1</translation>
    </message>
    <message>
        <source>redone: %1</source>
        <translation>wiederhergestellt: %1</translation>
    </message>
    <message>
        <source>&amp;View</source>
        <translation>&amp;Ansicht</translation>
    </message>
    <message>
        <source>&amp;Fit the whole scene</source>
        <translation>Ganze Szene &amp;einpassen</translation>
    </message>
    <message>
        <source>Zoom &amp;in</source>
        <translation>Ver&amp;größern</translation>
    </message>
    <message>
        <source>Zoom &amp;out</source>
        <translation>Ver&amp;kleinern</translation>
    </message>
    <message>
        <source>&amp;Exaggerate lateral distances</source>
        <translation>Seitliche Abstände &amp;überhöhen</translation>
    </message>
    <message>
        <source>Draw lateral distances larger than depths (not to scale; the y ruler stays in true millimetres) (Ctrl+E)</source>
        <translation>Seitliche Abstände größer als Tiefen zeichnen (nicht maßstäblich; das y-Lineal bleibt in echten Millimetern) (Strg+E)</translation>
    </message>
    <message>
        <source>&amp;Panels</source>
        <translation>&amp;Bereiche</translation>
    </message>
    <message>
        <source>&amp;Run</source>
        <translation>&amp;Lauf</translation>
    </message>
    <message>
        <source>&amp;Step</source>
        <translation>&amp;Schritt</translation>
    </message>
    <message>
        <source>&amp;Run / Pause</source>
        <translation>S&amp;tart / Pause</translation>
    </message>
    <message>
        <source>R&amp;eset</source>
        <translation>&amp;Zurücksetzen</translation>
    </message>
    <message>
        <source>Run the biopsy-target &amp;study</source>
        <translation>Biopsie-Ziel-St&amp;udie ausführen</translation>
    </message>
    <message>
        <source>&amp;Tools</source>
        <translation>&amp;Werkzeuge</translation>
    </message>
    <message>
        <source>&amp;Calibrate phantom to measurements…</source>
        <translation>Phantom an Messungen &amp;kalibrieren…</translation>
    </message>
    <message>
        <source>&amp;OpenIGTLink server…</source>
        <translation>&amp;OpenIGTLink-Server…</translation>
    </message>
    <message>
        <source>Set slice image &amp;scale (two clicks)…</source>
        <translation>&amp;Maßstab des Schnittbilds setzen (zwei Klicks)…</translation>
    </message>
    <message>
        <source>no slice image: File → Import slice image…</source>
        <translation>kein Schnittbild: Datei → Schnittbild importieren…</translation>
    </message>
    <message>
        <source>click two points of known distance on the image</source>
        <translation>zwei Punkte bekannten Abstands auf dem Bild anklicken</translation>
    </message>
    <message>
        <source>&amp;Move slice image (drag)</source>
        <translation>Schnittbild &amp;verschieben (ziehen)</translation>
    </message>
    <message>
        <source>drag the image to align it; uncheck Tools → Move slice image to edit targets</source>
        <translation>das Bild zum Ausrichten ziehen; Werkzeuge → Schnittbild verschieben abwählen, um Ziele zu bearbeiten</translation>
    </message>
    <message>
        <source>&amp;Remove slice image</source>
        <translation>Schnittbild &amp;entfernen</translation>
    </message>
    <message>
        <source>&amp;Help</source>
        <translation>&amp;Hilfe</translation>
    </message>
    <message>
        <source>&amp;Examples</source>
        <translation>&amp;Beispiele</translation>
    </message>
    <message>
        <source>&amp;Keyboard shortcuts</source>
        <translation>&amp;Tastenkürzel</translation>
    </message>
    <message>
        <source>Keyboard shortcuts</source>
        <translation>Tastenkürzel</translation>
    </message>
    <message>
        <source>&amp;About NeedleLab</source>
        <translation>&amp;Über NeedleLab</translation>
    </message>
    <message>
        <source>About NeedleLab</source>
        <translation>Über NeedleLab</translation>
    </message>
    <message>
        <source>x — mm, y — mm</source>
        <translation>x — mm, y — mm</translation>
    </message>
    <message>
        <source>x %1 mm, y %2 mm</source>
        <translation>x %1 mm, y %2 mm</translation>
    </message>
    <message>
        <source>How many times larger lateral distances are drawn when exaggerating</source>
        <translation>Wie viel größer seitliche Abstände beim Überhöhen gezeichnet werden</translation>
    </message>
    <message>
        <source>image</source>
        <translation>Bild</translation>
    </message>
    <message>
        <source>Quit</source>
        <translation>Beenden</translation>
    </message>
    <message>
        <source>controller of the study row</source>
        <translation>Regler der Studienzeile</translation>
    </message>
</context>
<context>
    <name>needlelab::ui::PhantomEditor</name>
    <message>
        <source>Tissue layers</source>
        <translation>Gewebeschichten</translation>
    </message>
    <message>
        <source>value</source>
        <translation>Wert</translation>
    </message>
    <message>
        <source>Needle, template, bevel and tissue model</source>
        <translation>Nadel, Template, Fase und Gewebemodell</translation>
    </message>
    <message>
        <source>μ = 0 Pa: this layer carries no load</source>
        <translation>μ = 0 Pa: diese Schicht trägt keine Last</translation>
    </message>
    <message>
        <source>edit layer %1</source>
        <translation>Schicht %1 bearbeiten</translation>
    </message>
    <message>
        <source>edit %1</source>
        <translation>%1 bearbeiten</translation>
    </message>
</context>
<context>
    <name>needlelab::ui::PickList</name>
    <message>
        <source>none chosen</source>
        <translation>nichts gewählt</translation>
    </message>
    <message>
        <source>Choose…</source>
        <translation>Auswählen…</translation>
    </message>
    <message>
        <source>Opens the list to check or uncheck entries</source>
        <translation>Öffnet die Liste, um Einträge an- oder abzuhaken</translation>
    </message>
    <message>
        <source>%1 of %2</source>
        <translation>%1 von %2</translation>
    </message>
    <message>
        <source>Other</source>
        <translation>Weitere</translation>
    </message>
    <message>
        <source>another, typed</source>
        <translation>ein weiterer, eingetippt</translation>
    </message>
    <message>
        <source>others, comma-separated</source>
        <translation>weitere, durch Kommas getrennt</translation>
    </message>
    <message>
        <source>What the list does not name, as the command line takes it</source>
        <translation>Was die Liste nicht nennt, so wie die Kommandozeile es annimmt</translation>
    </message>
    <message>
        <source>%1: give %2</source>
        <translation>%1: %2 angeben</translation>
    </message>
    <message>
        <source>Nothing chosen: open the list to choose</source>
        <translation>Nichts gewählt: zum Auswählen die Liste öffnen</translation>
    </message>
</context>
<context>
    <name>needlelab::ui::RobustnessPanel</name>
    <message>
        <source>Run campaign</source>
        <translation>Kampagne ausführen</translation>
    </message>
    <message>
        <source>Every sample of every chosen target × task × controller, on all processor cores, in the background</source>
        <translation>Jede Stichprobe jeder gewählten Kombination Ziel × Aufgabe × Regler, auf allen Prozessorkernen, im Hintergrund</translation>
    </message>
    <message>
        <source>Cancel</source>
        <translation>Abbrechen</translation>
    </message>
    <message>
        <source>Stop the campaign (a cancelled campaign shows nothing)</source>
        <translation>Die Kampagne anhalten (eine abgebrochene Kampagne zeigt nichts)</translation>
    </message>
    <message>
        <source>Samples of the tissue and the sensor noise per target × task × controller</source>
        <translation>Stichproben des Gewebes und des Sensorrauschens je Ziel × Aufgabe × Regler</translation>
    </message>
    <message>
        <source>Samples</source>
        <translation>Stichproben</translation>
    </message>
    <message>
        <source>Campaign seed: the same seed gives the same samples</source>
        <translation>Startwert der Kampagne: derselbe Startwert ergibt dieselben Stichproben</translation>
    </message>
    <message>
        <source>Seed</source>
        <translation>Startwert</translation>
    </message>
    <message>
        <source>all targets</source>
        <translation>alle Ziele</translation>
    </message>
    <message>
        <source>Comma-separated target ids, or empty for all</source>
        <translation>Durch Kommas getrennte Ziel-IDs, oder leer für alle</translation>
    </message>
    <message>
        <source>Targets</source>
        <translation>Ziele</translation>
    </message>
    <message>
        <source>both tasks</source>
        <translation>beide Aufgaben</translation>
    </message>
    <message>
        <source>point stabilisation</source>
        <translation>Punktstabilisierung</translation>
    </message>
    <message>
        <source>path following</source>
        <translation>Pfadverfolgung</translation>
    </message>
    <message>
        <source>Tasks</source>
        <translation>Aufgaben</translation>
    </message>
    <message>
        <source>The controllers the campaign runs, each on every target, task and sample</source>
        <translation>Die Regler, die die Kampagne ausführt, jeder auf jedem Ziel, jeder Aufgabe und jeder Stichprobe</translation>
    </message>
    <message>
        <source>Controllers</source>
        <translation>Regler</translation>
    </message>
    <message>
        <source>What varies between the samples&apos; tissues (nothing checked: none)</source>
        <translation>Was zwischen den Geweben der Stichproben variiert (nichts angehakt: nichts)</translation>
    </message>
    <message>
        <source>Tissue variation</source>
        <translation>Gewebevariation</translation>
    </message>
    <message>
        <source>How the tip is measured (one sensor)</source>
        <translation>Wie die Spitze gemessen wird (ein Sensor)</translation>
    </message>
    <message>
        <source>Sensor</source>
        <translation>Sensor</translation>
    </message>
    <message>
        <source>The tip estimate:</source>
        <translation>Die Schätzung der Spitze:</translation>
    </message>
    <message>
        <source>Filter</source>
        <translation>Filter</translation>
    </message>
    <message>
        <source> mm</source>
        <translation> mm</translation>
    </message>
    <message>
        <source>A hit: the biopsy core passes within this of the target (5 mm: a 0.5 cm³ lesion)</source>
        <translation>Ein Treffer: der Biopsiezylinder führt höchstens so weit am Ziel vorbei (5 mm: eine Läsion von 0,5 cm³)</translation>
    </message>
    <message>
        <source>Lesion radius</source>
        <translation>Läsionsradius</translation>
    </message>
    <message>
        <source>Length of the biopsy core, centred on the final tip</source>
        <translation>Länge des Biopsiezylinders, mittig um die Endlage der Spitze</translation>
    </message>
    <message>
        <source>Core length</source>
        <translation>Zylinderlänge</translation>
    </message>
    <message>
        <source>Box plots over all targets, or the histogram of one target</source>
        <translation>Boxplots über alle Ziele oder das Histogramm eines Ziels</translation>
    </message>
    <message>
        <source>box plots</source>
        <translation>Boxplots</translation>
    </message>
    <message>
        <source>histogram</source>
        <translation>Histogramm</translation>
    </message>
    <message>
        <source>What the box plots show</source>
        <translation>Was die Boxplots zeigen</translation>
    </message>
    <message>
        <source>pass distance</source>
        <translation>Passierabstand</translation>
    </message>
    <message>
        <source>base effort P</source>
        <translation>Basisaufwand P</translation>
    </message>
    <message>
        <source>template effort P</source>
        <translation>Template-Aufwand P</translation>
    </message>
    <message>
        <source>The target whose pass distances the histogram counts</source>
        <translation>Das Ziel, dessen Passierabstände das Histogramm zählt</translation>
    </message>
    <message>
        <source>The task shown</source>
        <translation>Die gezeigte Aufgabe</translation>
    </message>
    <message>
        <source>Export plot…</source>
        <translation>Diagramm exportieren…</translation>
    </message>
    <message>
        <source>Writes the plot shown as a figure: PNG, SVG or PDF (by the file&apos;s suffix), at the size, DPI and type size asked</source>
        <translation>Schreibt das gezeigte Diagramm als Abbildung: PNG, SVG oder PDF (nach der Dateiendung), in der gewünschten Größe, DPI und Schriftgröße</translation>
    </message>
    <message>
        <source>seed: &apos;%1&apos; is not a non-negative integer</source>
        <translation>Startwert: „%1“ ist keine nichtnegative ganze Zahl</translation>
    </message>
    <message>
        <source>targets: &apos;%1&apos; is not a target id</source>
        <translation>Ziele: „%1“ ist keine Ziel-ID</translation>
    </message>
    <message>
        <source>controllers</source>
        <translation>Regler</translation>
    </message>
    <message>
        <source>choose at least one</source>
        <translation>mindestens einen wählen</translation>
    </message>
    <message>
        <source>tissue variation</source>
        <translation>Gewebevariation</translation>
    </message>
    <message>
        <source>sensor</source>
        <translation>Sensor</translation>
    </message>
    <message>
        <source>choose one</source>
        <translation>einen wählen</translation>
    </message>
    <message>
        <source>controllers: %1</source>
        <translation>Regler: %1</translation>
    </message>
    <message>
        <source>campaign not started: %1</source>
        <translation>Kampagne nicht gestartet: %1</translation>
    </message>
    <message>
        <source>campaign failed: %1</source>
        <translation>Kampagne fehlgeschlagen: %1</translation>
    </message>
    <message>
        <source>campaign cancelled after %1 sample runs</source>
        <translation>Kampagne nach %1 Stichprobenläufen abgebrochen</translation>
    </message>
    <message>
        <source>campaign: %1 sample runs</source>
        <translation>Kampagne: %1 Stichprobenläufe</translation>
    </message>
    <message>
        <source>campaign running…</source>
        <translation>Kampagne läuft…</translation>
    </message>
    <message>
        <source>A session keeps the campaign&apos;s table, not its samples: run it again to plot them</source>
        <translation>Eine Sitzung behält die Tabelle der Kampagne, nicht ihre Stichproben: die Kampagne erneut ausführen, um sie darzustellen</translation>
    </message>
    <message>
        <source>Target</source>
        <translation>Ziel</translation>
    </message>
    <message>
        <source>Task</source>
        <translation>Aufgabe</translation>
    </message>
    <message>
        <source>Controller</source>
        <translation>Regler</translation>
    </message>
    <message>
        <source>n</source>
        <translation>n</translation>
    </message>
    <message>
        <source>Success [%]</source>
        <translation>Erfolg [%]</translation>
    </message>
    <message>
        <source>Hit [%]</source>
        <translation>Treffer [%]</translation>
    </message>
    <message>
        <source>Pass p50 [mm]</source>
        <translation>Passierabstand p50 [mm]</translation>
    </message>
    <message>
        <source>Pass p95 [mm]</source>
        <translation>Passierabstand p95 [mm]</translation>
    </message>
    <message>
        <source>P base p95 [%]</source>
        <translation>P Basis p95 [%]</translation>
    </message>
    <message>
        <source>P template p95 [%]</source>
        <translation>P Template p95 [%]</translation>
    </message>
    <message>
        <source>λ min p5</source>
        <translation>λ min p5</translation>
    </message>
    <message>
        <source>target %1</source>
        <translation>Ziel %1</translation>
    </message>
    <message>
        <source>Export plot</source>
        <translation>Diagramm exportieren</translation>
    </message>
    <message>
        <source>PNG (*.png);;SVG (*.svg);;PDF (*.pdf)</source>
        <translation>PNG (*.png);;SVG (*.svg);;PDF (*.pdf)</translation>
    </message>
    <message>
        <source>Export plot: the figure</source>
        <translation>Diagramm exportieren: die Abbildung</translation>
    </message>
    <message>
        <source>plot written to %1</source>
        <translation>Diagramm geschrieben nach %1</translation>
    </message>
</context>
<context>
    <name>needlelab::ui::SessionController</name>
    <message>
        <source>NeedleLab session (*.nlsession)</source>
        <translation>NeedleLab-Sitzung (*.nlsession)</translation>
    </message>
    <message>
        <source>NeedleLab session (*.nlsession *.json)</source>
        <translation>NeedleLab-Sitzung (*.nlsession *.json)</translation>
    </message>
    <message>
        <source>Phantom (*.json)</source>
        <translation>Phantom (*.json)</translation>
    </message>
    <message>
        <source>example: %1</source>
        <translation>Beispiel: %1</translation>
    </message>
    <message>
        <source>opened phantom %1</source>
        <translation>Phantom %1 geöffnet</translation>
    </message>
    <message>
        <source>could not open session: %1</source>
        <translation>Sitzung konnte nicht geöffnet werden: %1</translation>
    </message>
    <message>
        <source>opened session %1</source>
        <translation>Sitzung %1 geöffnet</translation>
    </message>
    <message>
        <source>%1: cannot be read</source>
        <translation>%1: kann nicht gelesen werden</translation>
    </message>
    <message>
        <source>new session on the bundled prostate phantom</source>
        <translation>neue Sitzung mit dem mitgelieferten Prostata-Phantom</translation>
    </message>
    <message>
        <source>opened example: %1</source>
        <translation>Beispiel geöffnet: %1</translation>
    </message>
    <message>
        <source>session saved to %1</source>
        <translation>Sitzung gespeichert nach %1</translation>
    </message>
    <message>
        <source>New session</source>
        <translation>Neue Sitzung</translation>
    </message>
    <message>
        <source>Open a phantom</source>
        <translation>Ein Phantom öffnen</translation>
    </message>
    <message>
        <source>Open phantom</source>
        <translation>Phantom öffnen</translation>
    </message>
    <message>
        <source>Open a session</source>
        <translation>Eine Sitzung öffnen</translation>
    </message>
    <message>
        <source>Open session</source>
        <translation>Sitzung öffnen</translation>
    </message>
    <message>
        <source>Open an example</source>
        <translation>Ein Beispiel öffnen</translation>
    </message>
    <message>
        <source>Open example</source>
        <translation>Beispiel öffnen</translation>
    </message>
    <message>
        <source>Save session</source>
        <translation>Sitzung speichern</translation>
    </message>
    <message>
        <source>%1: save the changes to the current session first?</source>
        <translation>%1: zuerst die Änderungen an der aktuellen Sitzung speichern?</translation>
    </message>
    <message>
        <source>Open %1</source>
        <translation>%1 öffnen</translation>
    </message>
    <message>
        <source>Open</source>
        <translation>Öffnen</translation>
    </message>
    <message>
        <source>autosave failed: %1</source>
        <translation>automatisches Speichern fehlgeschlagen: %1</translation>
    </message>
    <message>
        <source>an unsaved session</source>
        <translation>einer ungespeicherten Sitzung</translation>
    </message>
    <message>
        <source>Recover unsaved work</source>
        <translation>Ungespeicherte Arbeit wiederherstellen</translation>
    </message>
    <message>
        <source>NeedleLab did not close normally. Recover the work on %1 autosaved at %2?</source>
        <translation>NeedleLab wurde nicht normal beendet. Die um %2 automatisch gespeicherte Arbeit an %1 wiederherstellen?</translation>
    </message>
    <message>
        <source>recovered the work autosaved at %1: save it to keep it</source>
        <translation>die um %1 automatisch gespeicherte Arbeit wiederhergestellt: speichern, um sie zu behalten</translation>
    </message>
    <message>
        <source>could not recover: %1</source>
        <translation>Wiederherstellung nicht möglich: %1</translation>
    </message>
    <message>
        <source>The session was opened without a damaged table:
%1</source>
        <translation>Die Sitzung wurde ohne eine beschädigte Tabelle geöffnet:
%1</translation>
    </message>
    <message>
        <source>The work was recovered without a damaged table:
%1</source>
        <translation>Die Arbeit wurde ohne eine beschädigte Tabelle wiederhergestellt:
%1</translation>
    </message>
</context>
<context>
    <name>needlelab::ui::SimWorker</name>
    <message>
        <source>run finished after %1 steps: %2</source>
        <translation>Lauf beendet nach %1 Schritten: %2</translation>
    </message>
</context>
<context>
    <name>needlelab::ui::SimulationPresenter</name>
    <message>
        <source>study, target %1 · %2</source>
        <translation>Studie, Ziel %1 · %2</translation>
    </message>
    <message>
        <source>path following</source>
        <translation>Pfadverfolgung</translation>
    </message>
    <message>
        <source>point stabilisation</source>
        <translation>Punktstabilisierung</translation>
    </message>
    <message>
        <source> · other phantom</source>
        <translation> · anderes Phantom</translation>
    </message>
    <message>
        <source>⚠ 1 kept run: other phantom</source>
        <translation>⚠ 1 behaltener Lauf: anderes Phantom</translation>
    </message>
    <message>
        <source>⚠ %1 kept runs: other phantom</source>
        <translation>⚠ %1 behaltene Läufe: anderes Phantom</translation>
    </message>
    <message>
        <source>Made with another phantom than the one shown:</source>
        <translation>Mit einem anderen als dem gezeigten Phantom erstellt:</translation>
    </message>
    <message>
        <source>target %1</source>
        <translation>Ziel %1</translation>
    </message>
    <message>
        <source>J used (this step)</source>
        <translation>verwendetes J (dieser Schritt)</translation>
    </message>
    <message>
        <source>data-driven J (Broyden)</source>
        <translation>datengetriebenes J (Broyden)</translation>
    </message>
    <message>
        <source>mechanics J (nominal model)</source>
        <translation>Mechanik-J (Nominalmodell)</translation>
    </message>
    <message>
        <source>rows x, y, slope;
columns x_base, y_base, y_template</source>
        <translation>Zeilen x, y, Steigung;
Spalten x_base, y_base, y_template</translation>
    </message>
    <message>
        <source>Select or add a target to plan and steer.</source>
        <translation>Ein Ziel auswählen oder hinzufügen, um zu planen und zu steuern.</translation>
    </message>
    <message>
        <source>target %1: goal %2</source>
        <translation>Ziel %1: Sollwert %2</translation>
    </message>
    <message>
        <source>entry offset %1 mm · step %2</source>
        <translation>Eintrittsversatz %1 mm · Schritt %2</translation>
    </message>
    <message>
        <source>error %1 mm · lateral %2 mm
cond(J) %3%4</source>
        <translation>Fehler %1 mm · seitlich %2 mm
cond(J) %3%4</translation>
    </message>
    <message>
        <source> (damped)</source>
        <translation> (gedämpft)</translation>
    </message>
    <message>
        <source>regulated</source>
        <translation>begrenzt</translation>
    </message>
    <message>
        <source>insertion clipped</source>
        <translation>Vorschub gekappt</translation>
    </message>
    <message>
        <source>workspace limit</source>
        <translation>Arbeitsraumgrenze</translation>
    </message>
    <message>
        <source>base budget</source>
        <translation>Basisbudget</translation>
    </message>
    <message>
        <source>template budget</source>
        <translation>Template-Budget</translation>
    </message>
    <message>
        <source>stretch limit</source>
        <translation>Dehnungsgrenze</translation>
    </message>
    <message>
        <source>active: %1</source>
        <translation>aktiv: %1</translation>
    </message>
    <message>
        <source>stretch λ %1</source>
        <translation>Dehnung λ %1</translation>
    </message>
    <message>
        <source> (model predicted %1)</source>
        <translation> (Modell sagte %1 voraus)</translation>
    </message>
    <message>
        <source>run&apos;s min λ %1 at step %2</source>
        <translation>kleinstes λ des Laufs %1 bei Schritt %2</translation>
    </message>
    <message>
        <source>below the warning level %1</source>
        <translation>unter der Warnschwelle %1</translation>
    </message>
    <message>
        <source>least-squares residual %1</source>
        <translation>Residuum der kleinsten Quadrate %1</translation>
    </message>
    <message>
        <source>bevel %1 · F %2 · %3 flips</source>
        <translation>Fase %1 · F %2 · %3 Drehungen</translation>
    </message>
    <message>
        <source>as the phantom</source>
        <translation>wie im Phantom</translation>
    </message>
    <message>
        <source>turned 180°</source>
        <translation>um 180° gedreht</translation>
    </message>
    <message>
        <source>needle %1</source>
        <translation>Nadel %1</translation>
    </message>
</context>
<context>
    <name>needlelab::ui::SliceImageEditor</name>
    <message>
        <source>Opacity of the slice image under the plan (File → Import slice image…)</source>
        <translation>Deckkraft des Schnittbilds unter dem Plan (Datei → Schnittbild importieren…)</translation>
    </message>
    <message>
        <source>Import slice image</source>
        <translation>Schnittbild importieren</translation>
    </message>
    <message>
        <source>Slice images (*.png *.jpg *.jpeg *.dcm *.dicom);;All files (*)</source>
        <translation>Schnittbilder (*.png *.jpg *.jpeg *.dcm *.dicom);;Alle Dateien (*)</translation>
    </message>
    <message>
        <source>remove slice image</source>
        <translation>Schnittbild entfernen</translation>
    </message>
    <message>
        <source>%1 has %2 frames. The frame to show (from 0):</source>
        <translation>%1 hat %2 Einzelbilder. Das zu zeigende Einzelbild (ab 0):</translation>
    </message>
    <message>
        <source>, frame %1</source>
        <translation>, Einzelbild %1</translation>
    </message>
    <message>
        <source>import slice image</source>
        <translation>Schnittbild importieren</translation>
    </message>
    <message>
        <source>slice image %1 (%2 × %3 px, %4 mm per pixel%5)</source>
        <translation>Schnittbild %1 (%2 × %3 px, %4 mm pro Pixel%5)</translation>
    </message>
    <message>
        <source>, from the DICOM</source>
        <translation>, aus dem DICOM</translation>
    </message>
    <message>
        <source>; set its scale with Tools → Set slice image scale</source>
        <translation>; Maßstab mit Werkzeuge → Maßstab des Schnittbilds setzen festlegen</translation>
    </message>
    <message>
        <source>the two points are the same: no scale</source>
        <translation>die beiden Punkte sind gleich: kein Maßstab</translation>
    </message>
    <message>
        <source>Set slice image scale</source>
        <translation>Maßstab des Schnittbilds setzen</translation>
    </message>
    <message>
        <source>The two points are %1 mm apart at the image&apos;s present scale. Their true distance (mm):</source>
        <translation>Die beiden Punkte liegen beim jetzigen Maßstab des Bildes %1 mm auseinander. Ihr wahrer Abstand (mm):</translation>
    </message>
    <message>
        <source>set slice image scale</source>
        <translation>Maßstab des Schnittbilds setzen</translation>
    </message>
    <message>
        <source>slice image: %1 mm per pixel</source>
        <translation>Schnittbild: %1 mm pro Pixel</translation>
    </message>
    <message>
        <source>move slice image</source>
        <translation>Schnittbild verschieben</translation>
    </message>
    <message>
        <source>slice image opacity</source>
        <translation>Deckkraft des Schnittbilds</translation>
    </message>
    <message>
        <source>slice image not shown: %1</source>
        <translation>Schnittbild nicht angezeigt: %1</translation>
    </message>
</context>
<context>
    <name>needlelab::ui::SliceView</name>
    <message>
        <source>Show slice &amp;legends</source>
        <translation>&amp;Legenden des Schnitts zeigen</translation>
    </message>
    <message>
        <source>The layer and line legend and the compression bar (they move out of the targets&apos; way)</source>
        <translation>Die Schicht- und Linienlegende und der Stauchungsbalken (sie weichen den Zielen aus)</translation>
    </message>
    <message>
        <source>&amp;Measure distance (Shift+drag)</source>
        <translation>Abstand &amp;messen (Umschalt+Ziehen)</translation>
    </message>
    <message>
        <source>Drag on the slice to measure a distance in mm (also Shift+drag); Escape or a click clears it</source>
        <translation>Auf dem Schnitt ziehen, um einen Abstand in mm zu messen (auch Umschalt+Ziehen); Escape oder ein Klick löscht ihn</translation>
    </message>
    <message>
        <source>%1
%2 × %3 pixels, %4 × %5 mm per pixel</source>
        <translation>%1
%2 × %3 Pixel, %4 × %5 mm pro Pixel</translation>
    </message>
    <message>
        <source>%1: %2–%3 mm, μ %4 Pa, α %5</source>
        <translation>%1: %2–%3 mm, μ %4 Pa, α %5</translation>
    </message>
    <message>
        <source>Template at x = %1 mm, holes every %2 mm, row 0 at y = %3 mm (at its start; it is drawn where its input moves it)</source>
        <translation>Template bei x = %1 mm, Löcher alle %2 mm, Reihe 0 bei y = %3 mm (zu Beginn; es wird dort gezeichnet, wohin seine Stellgröße es bewegt)</translation>
    </message>
    <message>
        <source>template</source>
        <translation>Template</translation>
    </message>
    <message>
        <source>Target %1%2
depth %3 mm, y %4 mm</source>
        <translation>Ziel %1%2
Tiefe %3 mm, y %4 mm</translation>
    </message>
    <message>
        <source>entry offset %1 mm, template %2</source>
        <translation>Eintrittsversatz %1 mm, Template %2</translation>
    </message>
    <message>
        <source>%1 mm (Δx %2, Δy %3)</source>
        <translation>%1 mm (Δx %2, Δy %3)</translation>
    </message>
    <message>
        <source>&amp;Clear measurement</source>
        <translation>Messung &amp;löschen</translation>
    </message>
    <message>
        <source>Legends back to their &amp;corners</source>
        <translation>Legenden zurück in ihre &amp;Ecken</translation>
    </message>
    <message>
        <source>x [mm]</source>
        <translation>x [mm]</translation>
    </message>
    <message>
        <source>y [mm]</source>
        <translation>y [mm]</translation>
    </message>
    <message>
        <source>NOT TO SCALE: lateral distances ×%1 (Ctrl+E)</source>
        <translation>NICHT MASSSTÄBLICH: seitliche Abstände ×%1 (Strg+E)</translation>
    </message>
    <message>
        <source>planned path</source>
        <translation>geplanter Pfad</translation>
    </message>
    <message>
        <source>tip trace</source>
        <translation>Spur der Spitze</translation>
    </message>
    <message>
        <source>cut rest path</source>
        <translation>Schnittkanal in Ruhelage</translation>
    </message>
    <message>
        <source>bevel turned</source>
        <translation>Fase gedreht</translation>
    </message>
    <message>
        <source>near an organ at risk</source>
        <translation>nahe einem Risikoorgan</translation>
    </message>
    <message>
        <source>needle: tissue stretch λ</source>
        <translation>Nadel: Gewebedehnung λ</translation>
    </message>
</context>
<context>
    <name>needlelab::ui::StudyPanel</name>
    <message>
        <source>all</source>
        <translation>alle</translation>
    </message>
    <message>
        <source>Biopsy target ids to run, comma-separated (e.g. 8,9); empty: every target of the phantom</source>
        <translation>Auszuführende Biopsie-Ziel-IDs, durch Kommas getrennt (z. B. 8,9); leer: jedes Ziel des Phantoms</translation>
    </message>
    <message>
        <source>path</source>
        <translation>Pfad</translation>
    </message>
    <message>
        <source>Path following: the goal moves along the planned path ahead of the tip</source>
        <translation>Pfadverfolgung: der Sollwert bewegt sich entlang des geplanten Pfads vor der Spitze her</translation>
    </message>
    <message>
        <source>point</source>
        <translation>Punkt</translation>
    </message>
    <message>
        <source>Point stabilisation: the goal is the target at every step</source>
        <translation>Punktstabilisierung: der Sollwert ist in jedem Schritt das Ziel</translation>
    </message>
    <message>
        <source>The controllers the study runs, each on every target and task</source>
        <translation>Die Regler, die die Studie ausführt, jeder auf jedem Ziel und jeder Aufgabe</translation>
    </message>
    <message>
        <source>Controllers</source>
        <translation>Regler</translation>
    </message>
    <message>
        <source>Targets</source>
        <translation>Ziele</translation>
    </message>
    <message>
        <source>Tasks</source>
        <translation>Aufgaben</translation>
    </message>
    <message>
        <source>Run the study</source>
        <translation>Studie ausführen</translation>
    </message>
    <message>
        <source>Every chosen biopsy target × task × controller, on all processor cores, in the background (Run menu)</source>
        <translation>Jede gewählte Kombination Biopsieziel × Aufgabe × Regler, auf allen Prozessorkernen, im Hintergrund (Menü Lauf)</translation>
    </message>
    <message>
        <source>Cancel</source>
        <translation>Abbrechen</translation>
    </message>
    <message>
        <source>Stop the study; the finished runs are kept</source>
        <translation>Die Studie anhalten; die beendeten Läufe bleiben erhalten</translation>
    </message>
    <message>
        <source>point stabilisation</source>
        <translation>Punktstabilisierung</translation>
    </message>
    <message>
        <source>path following</source>
        <translation>Pfadverfolgung</translation>
    </message>
    <message>
        <source>Which task the table shows</source>
        <translation>Welche Aufgabe die Tabelle zeigt</translation>
    </message>
    <message>
        <source>Runs finished of the study&apos;s runs</source>
        <translation>Beendete Läufe von allen Läufen der Studie</translation>
    </message>
    <message>
        <source>show</source>
        <translation>zeigen</translation>
    </message>
    <message>
        <source>Targets: &apos;%1&apos; is not a target id</source>
        <translation>Ziele: „%1“ ist keine Ziel-ID</translation>
    </message>
    <message>
        <source>Tasks: choose path, point or both</source>
        <translation>Aufgaben: Pfad, Punkt oder beide wählen</translation>
    </message>
    <message>
        <source>Controllers: %1</source>
        <translation>Regler: %1</translation>
    </message>
    <message>
        <source>Controllers: choose at least one</source>
        <translation>Regler: mindestens einen wählen</translation>
    </message>
    <message>
        <source>study not started: %1</source>
        <translation>Studie nicht gestartet: %1</translation>
    </message>
    <message>
        <source>study failed: %1</source>
        <translation>Studie fehlgeschlagen: %1</translation>
    </message>
    <message>
        <source>study cancelled: %1 runs finished</source>
        <translation>Studie abgebrochen: %1 Läufe beendet</translation>
    </message>
    <message>
        <source>study: %1 of %2 runs reached the goal</source>
        <translation>Studie: %1 von %2 Läufen erreichten das Ziel</translation>
    </message>
    <message>
        <source>study running…</source>
        <translation>Studie läuft…</translation>
    </message>
    <message>
        <source>Target</source>
        <translation>Ziel</translation>
    </message>
    <message>
        <source>Depth x [mm]</source>
        <translation>Tiefe x [mm]</translation>
    </message>
    <message>
        <source>Target y [mm]</source>
        <translation>Ziel y [mm]</translation>
    </message>
    <message>
        <source>%1: P base / template [% of depth]</source>
        <translation>%1: P Basis / Template [% der Tiefe]</translation>
    </message>
    <message>
        <source>The target&apos;s depth along the insertion axis</source>
        <translation>Die Tiefe des Ziels entlang der Einführachse</translation>
    </message>
    <message>
        <source>The target&apos;s lateral position y on the slice (not the needle&apos;s deflection)</source>
        <translation>Die seitliche Position y des Ziels im Schnitt (nicht die Auslenkung der Nadel)</translation>
    </message>
    <message>
        <source>n/a</source>
        <translation>k. A.</translation>
    </message>
    <message>
        <source>Effort P: the largest lateral excursion of the base / of the template from its start during the run, in % of the target depth (the paper&apos;s Table II); ✗ and the reason when the run failed; n/a: the template never held the needle (disabled), so it has no effort; a click on a cell shows the run on the charts and sets the controller dock to it</source>
        <translation>Aufwand P: die größte seitliche Auslenkung der Basis / des Templates aus der Startlage während des Laufs, in % der Zieltiefe (Tabelle II des Artikels); ✗ und der Grund, wenn der Lauf fehlschlug; k. A.: das Template hielt die Nadel nie (deaktiviert), hat also keinen Aufwand; ein Klick auf eine Zelle zeigt den Lauf in den Diagrammen und stellt das Regler-Dock darauf ein</translation>
    </message>
    <message>
        <source>target %1: a session keeps the study&apos;s table, not its runs; run the study again to chart them</source>
        <translation>Ziel %1: eine Sitzung behält die Tabelle der Studie, nicht ihre Läufe; die Studie erneut ausführen, um sie in den Diagrammen zu zeigen</translation>
    </message>
    <message>
        <source>study runs of target %1 (%2)</source>
        <translation>Studienläufe von Ziel %1 (%2)</translation>
    </message>
</context>
<context>
    <name>needlelab::ui::TargetsPanel</name>
    <message>
        <source>Name</source>
        <translation>Name</translation>
    </message>
    <message>
        <source>x [mm]</source>
        <translation>x [mm]</translation>
    </message>
    <message>
        <source>y [mm]</source>
        <translation>y [mm]</translation>
    </message>
    <message>
        <source>entry [mm]</source>
        <translation>Eintritt [mm]</translation>
    </message>
    <message>
        <source>hole</source>
        <translation>Loch</translation>
    </message>
    <message>
        <source>straight error [mm]</source>
        <translation>Fehler gerade [mm]</translation>
    </message>
    <message>
        <source>warnings</source>
        <translation>Warnungen</translation>
    </message>
    <message>
        <source>The target&apos;s name (double-click to rename)</source>
        <translation>Der Name des Ziels (Doppelklick zum Umbenennen)</translation>
    </message>
    <message>
        <source>Planned entry offset: where base and template start (free entry: so that a straight insertion reaches the target; through a hole: the centre of the hole nearest to that)</source>
        <translation>Geplanter Eintrittsversatz: wo Basis und Template beginnen (freier Eintritt: so, dass eine gerade Einführung das Ziel erreicht; durch ein Loch: die Mitte des nächstgelegenen Lochs)</translation>
    </message>
    <message>
        <source>The template hole the planned entry uses, as on the device: rows by their offset from the reference row (template.hole_pitch_mm apart), and the offset from the hole&apos;s centre when the entry falls between holes</source>
        <translation>Das Template-Loch des geplanten Eintritts, wie am Gerät: Reihen nach ihrem Versatz von der Referenzreihe (im Abstand template.hole_pitch_mm) und der Versatz von der Lochmitte, wenn der Eintritt zwischen Löcher fällt</translation>
    </message>
    <message>
        <source>How far the straight insertion from the entry passes from the target at its depth (y of the target minus y of that insertion&apos;s tip): 0 for a free entry; through a hole, what steering must correct (at most half a pitch)</source>
        <translation>Wie weit die gerade Einführung vom Eintritt aus in der Tiefe des Ziels an ihm vorbeigeht (y des Ziels minus y der Spitze dieser Einführung): 0 bei freiem Eintritt; durch ein Loch das, was die Steuerung korrigieren muss (höchstens ein halber Lochabstand)</translation>
    </message>
    <message>
        <source>The planned path within the margin of an organ at risk, or the target outside the biopsy organ</source>
        <translation>Der geplante Pfad innerhalb des Sicherheitsabstands eines Risikoorgans oder das Ziel außerhalb des Biopsieorgans</translation>
    </message>
    <message>
        <source>Click the slice to add a target, drag it to move; double-click a name to rename</source>
        <translation>Auf den Schnitt klicken, um ein Ziel hinzuzufügen, ziehen, um es zu verschieben; Doppelklick auf einen Namen zum Umbenennen</translation>
    </message>
    <message>
        <source>Entry</source>
        <translation>Eintritt</translation>
    </message>
    <message>
        <source>free</source>
        <translation>frei</translation>
    </message>
    <message>
        <source>through the nearest hole</source>
        <translation>durch das nächste Loch</translation>
    </message>
    <message>
        <source>Free: base and template start at the offset that makes a straight insertion hit the target. Through the nearest hole: at the centre of the template hole nearest to it (the phantom&apos;s planning.entry); steering corrects the rest</source>
        <translation>Frei: Basis und Template beginnen bei dem Versatz, mit dem eine gerade Einführung das Ziel trifft. Durch das nächste Loch: in der Mitte des ihm nächstgelegenen Template-Lochs (planning.entry des Phantoms); die Steuerung korrigiert den Rest</translation>
    </message>
    <message>
        <source>Organ-at-risk margin</source>
        <translation>Sicherheitsabstand zu Risikoorganen</translation>
    </message>
    <message>
        <source>Warn when a planned path or the needle passes this close to an organ marked at_risk</source>
        <translation>Warnen, wenn ein geplanter Pfad oder die Nadel so nah an einem als at_risk markierten Organ vorbeiführt</translation>
    </message>
    <message>
        <source>Delete target</source>
        <translation>Ziel löschen</translation>
    </message>
    <message>
        <source>Remove the selected target (undo with Ctrl+Z)</source>
        <translation>Das ausgewählte Ziel entfernen (rückgängig mit Strg+Z)</translation>
    </message>
    <message>
        <source>entry through the nearest hole</source>
        <translation>Eintritt durch das nächste Loch</translation>
    </message>
    <message>
        <source>free entry</source>
        <translation>freier Eintritt</translation>
    </message>
    <message>
        <source>⚠ Target %1: %2</source>
        <translation>⚠ Ziel %1: %2</translation>
    </message>
</context>
</TS>
