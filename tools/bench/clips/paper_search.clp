;;; The search of rules/paper.yaml in CLIPS 6.30, for timing side by side with kbc
;;; (tools/bench/clips_vs_kbc.sh). One axis of the linear example with the oracle predictor: the
;;; prediction steps a copy of the ARX plant and its P servo one sample with the candidate reference.
;;;
;;; The rules are those of rules/paper.yaml that decide on this scenario, with learn_start = 0,
;;; bound_action = 3 and max_dc = 0 (the defaults): new_sample (with start_at_root, which backward
;;; chaining chooses there), remember_best, converged, stop_at_bound, timeout (with its change of K),
;;; increase, decrease, and learn_from_sample, so that both engines fire the same rules. Salience as
;;; in paper.yaml; the learn group runs after the search (salience -10: nothing of the search holds
;;; once done = 1). Expressions are written in paper.yaml's order of operations, so that the chosen
;;; references agree to the last bit.
;;;
;;; The globals below are set by params.clp, which the script writes from the kbc sample dump.

(defglobal
   ?*K* = 0.6 ?*eps* = 0.01 ?*a0* = -30.0 ?*b0* = 30.0 ?*N* = 60 ?*delta* = 0.05
   ?*K-low* = 0.1 ?*K-high* = 0.9 ?*learn-rate* = 0.2
   ?*pa1* = 0.0 ?*pa2* = 0.0 ?*pb1* = 0.0 ?*pb2* = 0.0 ?*kp* = 0.0
   ?*y0* = 0.0 ?*y1* = 0.0 ?*u1* = 0.0 ?*desired* = 0.0
   ?*fired* = 0 ?*predictions* = 0 ?*sample* = FALSE)

;;; X(k+1) of the plant under its servo, u(k) = kp (r - y(k)), with r = Xd(k) + c held.
(deffunction predict (?c)
   (bind ?*predictions* (+ ?*predictions* 1))
   (bind ?u0 (* ?*kp* (- (+ ?*desired* ?c) ?*y0*)))
   (+ (* ?*pa1* ?*y0*) (* ?*pa2* ?*y1*) (* ?*pb1* ?u0) (* ?*pb2* ?*u1*)))

(deftemplate sample (slot k (default -1)) (slot target (default 0.0)))
(deftemplate node
   (slot k (default -1)) (slot a (default 0.0)) (slot b (default 0.0)) (slot c (default 0.0))
   (slot e (default 0.0)) (slot target (default 0.0)) (slot iter (default 0))
   (slot best-c (default 0.0)) (slot best-e (default 0.0)) (slot done (default 1))
   (slot dir (default 0)) (slot turns (default 0)))
(deftemplate experience
   (slot k (default -1)) (slot count (default 0)) (slot last-c (default 0.0)) (slot last-dc (default 0.0))
   (slot err-hold (default 0.0)) (slot err-trend (default 0.0)))

;;; new_sample + start_at_root: a new sample starts the search at the root node [a0, b0], c = 0.
(defrule new-sample
   (sample (k ?k) (target ?t))
   ?n <- (node (k ?nk&~?k))
   =>
   (bind ?*fired* (+ ?*fired* 1))
   (bind ?e (- (predict 0.0) ?t))
   (modify ?n (k ?k) (target ?t) (iter 0) (done 0) (dir 0) (turns 0)
              (a ?*a0*) (b ?*b0*) (c 0.0) (e ?e) (best-c 0.0) (best-e ?e)))

(defrule remember-best
   (declare (salience 40))
   ?n <- (node (done 0) (c ?c) (e ?e) (best-e ?be&:(< (abs ?e) (abs ?be))))
   =>
   (bind ?*fired* (+ ?*fired* 1))
   (modify ?n (best-c ?c) (best-e ?e)))

(defrule converged
   (declare (salience 30))
   ?n <- (node (done 0) (e ?e&:(<= (abs ?e) ?*eps*)))
   =>
   (bind ?*fired* (+ ?*fired* 1))
   (modify ?n (done 1)))

(defrule stop-at-bound
   (declare (salience 24))
   ?n <- (node (done 0) (c ?c) (e ?e&:(> (abs ?e) ?*eps*)) (best-c ?bc) (best-e ?be))
   (test (or (and (< (- ?*b0* ?c) ?*delta*) (< ?e 0)) (and (< (- ?c ?*a0*) ?*delta*) (> ?e 0))))
   =>
   (bind ?*fired* (+ ?*fired* 1))
   (modify ?n (c ?bc) (e ?be) (done 1)))

(defrule timeout
   (declare (salience 20))
   ?n <- (node (done 0) (e ?e&:(> (abs ?e) ?*eps*)) (iter ?i&:(>= ?i ?*N*)) (turns ?tu)
               (best-c ?bc) (best-e ?be))
   =>
   (bind ?*fired* (+ ?*fired* 1))
   (modify ?n (c ?bc) (e ?be) (done 1))
   (if (>= (* 2 ?tu) ?i)
      then (bind ?*K* (/ (+ ?*K* ?*K-high*) 2))
      else (bind ?*K* (/ (+ ?*K* ?*K-low*) 2))))

(defrule increase
   (declare (salience 10))
   ?n <- (node (done 0) (e ?e&:(< ?e 0)&:(> (abs ?e) ?*eps*)) (iter ?i&:(< ?i ?*N*))
               (b ?b) (c ?c) (dir ?d) (turns ?tu) (target ?t))
   =>
   (bind ?*fired* (+ ?*fired* 1))
   (bind ?new (- ?b (* (- ?b ?c) ?*K*)))
   (modify ?n (a ?c) (c ?new) (iter (+ ?i 1)) (turns (+ ?tu (if (= ?d -1) then 1 else 0))) (dir 1)
              (e (- (predict ?new) ?t))))

(defrule decrease
   (declare (salience 10))
   ?n <- (node (done 0) (e ?e&:(> ?e 0)&:(> (abs ?e) ?*eps*)) (iter ?i&:(< ?i ?*N*))
               (a ?a) (c ?c) (dir ?d) (turns ?tu) (target ?t))
   =>
   (bind ?*fired* (+ ?*fired* 1))
   (bind ?new (+ ?a (* (- ?c ?a) ?*K*)))
   (modify ?n (b ?c) (c ?new) (iter (+ ?i 1)) (turns (+ ?tu (if (= ?d 1) then 1 else 0))) (dir -1)
              (e (- (predict ?new) ?t))))

;;; learn_from_sample: the experience a learned start node would use (learn_start = 0 never does).
(defrule learn-from-sample
   (declare (salience -10))
   (node (done 1) (k ?k) (c ?c))
   ?x <- (experience (k ?xk&~?k) (count ?n) (last-c ?lc) (last-dc ?ldc) (err-hold ?eh) (err-trend ?et))
   =>
   (bind ?*fired* (+ ?*fired* 1))
   (bind ?w (if (>= ?n 2) then (max ?*learn-rate* (/ 1 (- ?n 1))) else 0))
   (modify ?x
      (err-hold (if (>= ?n 2) then (+ ?eh (* (- (** (- ?c ?lc) 2) ?eh) ?w)) else 0))
      (err-trend (if (>= ?n 2) then (+ ?et (* (- (** (- (- ?c ?lc) ?ldc) 2) ?et) ?w)) else 0))
      (last-dc (if (>= ?n 1) then (- ?c ?lc) else 0))
      (last-c ?c) (count (+ ?n 1)) (k ?k)))

;;; Replays the samples kbc dumped (one line per sample: k y(k) y(k-1) u(k-1) u(k-2) Xd(k) Xd(k+1)
;;; and kbc's reference and iterations), deciding each with the rules; writes "k reference
;;; iterations" per sample to ?out. Only assert/modify + (run) are timed.
(deffunction replay (?in ?out)
   (open ?in in "r")
   (open ?out res "w")
   (bind ?*fired* 0)
   (bind ?*predictions* 0)
   (bind ?busy 0.0)
   (bind ?samples 0)
   (bind ?k (read in))
   (while (neq ?k EOF)
      (bind ?*y0* (read in))
      (bind ?*y1* (read in))
      (bind ?*u1* (read in))
      (bind ?u2 (read in))
      (bind ?*desired* (read in))
      (bind ?target (read in))
      (bind ?kbc-reference (read in))
      (bind ?kbc-iterations (read in))
      (bind ?t0 (time))
      (bind ?*sample* (modify ?*sample* (k ?k) (target ?target)))
      (run)
      (bind ?busy (+ ?busy (- (time) ?t0)))
      (do-for-fact ((?n node)) TRUE (printout res ?k " " (+ ?*desired* ?n:c) " " ?n:iter crlf))
      (bind ?samples (+ ?samples 1))
      (bind ?k (read in)))
   (close in)
   (close res)
   (printout t "clips: " ?samples " samples, " ?*fired* " firings, " ?*predictions* " predictions, "
               ?busy " s in assert+run, " (* 1e6 (/ ?busy (max ?samples 1))) " us/sample" crlf))

(deffacts start (node) (experience) (sample))
