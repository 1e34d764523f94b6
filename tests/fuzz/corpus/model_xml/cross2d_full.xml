<?xml version='1.0' encoding='US-ASCII' ?>
<LWPR nIn='2' nOut='1' kernel='Gaussian'>
	<integer name='n_data'> 150 </integer>
	<vector name='mean_x' length='2'>
	 -0.051153017056331004
	 -0.025568550460144789
	</vector>
	<vector name='var_x' length='2'>
	 0.31000344151147985
	 0.33995196795424504
	</vector>
	<integer name='diag_only'> 0 </integer>
	<integer name='update_D'> 1 </integer>
	<integer name='meta'> 1 </integer>
	<scalar name='meta_rate'> 250 </scalar>
	<scalar name='penalty'> 9.9999999999999995e-07 </scalar>
	<matrix name='init_alpha' rows='2' columns='2'>
	 50 50
	 50 50
	</matrix>
	<vector name='norm_in' length='2'>
	 1
	 1
	</vector>
	<vector name='norm_out' length='1'>
	 1
	</vector>
	<matrix name='init_D' rows='2' columns='2'>
	 20 0
	 0 20
	</matrix>
	<matrix name='init_M' rows='2' columns='2'>
	 4.4721359549995796 0
	 0 4.4721359549995796
	</matrix>
	<scalar name='w_gen'> 0.10000000000000001 </scalar>
	<scalar name='w_prune'> 1 </scalar>
	<scalar name='init_lambda'> 0.999 </scalar>
	<scalar name='final_lambda'> 0.99999000000000005 </scalar>
	<scalar name='tau_lambda'> 0.99990000000000001 </scalar>
	<scalar name='init_S2'> 1e-10 </scalar>
	<scalar name='add_threshold'> 0.5 </scalar>
	<SubModel out_dim='0' numRFS='12'>
		<integer name='n_pruned'> 0 </integer>
		<ReceptiveField nReg='2'>
			<matrix name='D' rows='2' columns='2'>
			 20 0
			 0 20
			</matrix>
			<matrix name='M' rows='2' columns='2'>
			 4.4721359549995796 0
			 0 4.4721359549995796
			</matrix>
			<matrix name='alpha' rows='2' columns='2'>
			 50 50
			 50 50
			</matrix>
			<scalar name='beta0'> 0.71140497774250278 </scalar>
			<vector name='beta' length='2'>
			 0.92274422724036054
			 0.46041784262022617
			</vector>
			<vector name='c' length='2'>
			 0.11753197924635805
			 -0.60847249047767638
			</vector>
			<matrix name='SXresYres' rows='2' columns='2'>
			 -0.43572754437043126 -0.14125828059593334
			 0.18003163966624336 -0.043399048539132477
			</matrix>
			<vector name='SSs2' length='2'>
			 0.42327892213827817
			 0.16789880879814623
			</vector>
			<vector name='SSYres' length='2'>
			 0.39057818191561822
			 0.077303607325348342
			</vector>
			<matrix name='SSXres' rows='2' columns='2'>
			 -0.33526610034561094 -0.15004072924907427
			 0.23323361176839585 -0.18178063003247802
			</matrix>
			<matrix name='U' rows='2' columns='2'>
			 -0.92421859673379303 -0.9559026319895304
			 0.38186383103328675 -0.29368377237342946
			</matrix>
			<matrix name='P' rows='2' columns='2'>
			 -0.79206897109817598 -0.89363784247843259
			 0.55101636195388515 -1.0826796886392505
			</matrix>
			<vector name='H' length='2'>
			 0
			 0
			</vector>
			<vector name='r' length='2'>
			 0
			 0
			</vector>
			<matrix name='h' rows='2' columns='2'>
			 0 0
			 0 0
			</matrix>
			<matrix name='b' rows='2' columns='2'>
			 3.9120230054301461 3.9120230054301461
			 0 3.9120230054301461
			</matrix>
			<vector name='sum_w' length='2'>
			 9.4728978101811521
			 9.4728978101811521
			</vector>
			<vector name='sum_e_cv2' length='2'>
			 0
			 0
			</vector>
			<scalar name='sum_e2'> 0 </scalar>
			<scalar name='SSp'> 1.8047627882208737 </scalar>
			<vector name='n_data' length='2'>
			 65.781028708707339
			 65.781028708707339
			</vector>
			<integer name='trustworthy'> 1 </integer>
			<vector name='lambda' length='2'>
			 0.99900670949733616
			 0.99900670949733616
			</vector>
			<vector name='mean_x' length='2'>
			 0.10849632806629456
			 -0.56198698442848649
			</vector>
			<vector name='var_x' length='2'>
			 0.045282613354164704
			 0.05283899489771484
			</vector>
			<scalar name='w'> 0 </scalar>
			<vector name='s' length='2'>
			 0.75670895110925007
			 0.022706376433173685
			</vector>
		</ReceptiveField>
		<ReceptiveField nReg='2'>
			<matrix name='D' rows='2' columns='2'>
			 20 0
			 0 20
			</matrix>
			<matrix name='M' rows='2' columns='2'>
			 4.4721359549995796 0
			 0 4.4721359549995796
			</matrix>
			<matrix name='alpha' rows='2' columns='2'>
			 50 50
			 50 50
			</matrix>
			<scalar name='beta0'> 0.71906063378807084 </scalar>
			<vector name='beta' length='2'>
			 1.1250847118634697
			 0.28760228867344323
			</vector>
			<vector name='c' length='2'>
			 -0.30726218157654928
			 0.11959127308779705
			</vector>
			<matrix name='SXresYres' rows='2' columns='2'>
			 0.63141401695563026 0.097980996159991215
			 -0.23722323426238096 0.040779260584246114
			</matrix>
			<vector name='SSs2' length='2'>
			 0.55364005311245312
			 0.18546467047065684
			</vector>
			<vector name='SSYres' length='2'>
			 0.62289195963210031
			 0.053340063695426876
			</vector>
			<matrix name='SSXres' rows='2' columns='2'>
			 0.48820178133009268 0.097162504353722229
			 -0.25163815920124999 0.16941891475617302
			</matrix>
			<matrix name='U' rows='2' columns='2'>
			 0.93611308467950782 0.92323124861995398
			 -0.35169915082612385 0.38424479381201859
			</matrix>
			<matrix name='P' rows='2' columns='2'>
			 0.88180358083834498 0.52388686269547347
			 -0.45451581363485327 0.91348349163339715
			</matrix>
			<vector name='H' length='2'>
			 0
			 0
			</vector>
			<vector name='r' length='2'>
			 0
			 0
			</vector>
			<matrix name='h' rows='2' columns='2'>
			 0 0
			 0 0
			</matrix>
			<matrix name='b' rows='2' columns='2'>
			 3.9120230054301461 3.9120230054301461
			 0 3.9120230054301461
			</matrix>
			<vector name='sum_w' length='2'>
			 13.623553917648794
			 13.623553917648794
			</vector>
			<vector name='sum_e_cv2' length='2'>
			 0
			 0
			</vector>
			<scalar name='sum_e2'> 0 </scalar>
			<scalar name='SSp'> 3.024941324248994 </scalar>
			<vector name='n_data' length='2'>
			 75.086281228048819
			 75.086281228048819
			</vector>
			<integer name='trustworthy'> 1 </integer>
			<vector name='lambda' length='2'>
			 0.99900769234547648
			 0.99900769234547648
			</vector>
			<vector name='mean_x' length='2'>
			 -0.27908952357243361
			 0.12779193278407658
			</vector>
			<vector name='var_x' length='2'>
			 0.042568887018969243
			 0.033407684203764804
			</vector>
			<scalar name='w'> 0.43532415016612735 </scalar>
			<vector name='s' length='2'>
			 0.079941531088800935
			 0.17937084050330659
			</vector>
		</ReceptiveField>
		<ReceptiveField nReg='2'>
			<matrix name='D' rows='2' columns='2'>
			 20 0
			 0 20
			</matrix>
			<matrix name='M' rows='2' columns='2'>
			 4.4721359549995796 0
			 0 4.4721359549995796
			</matrix>
			<matrix name='alpha' rows='2' columns='2'>
			 50 50
			 50 50
			</matrix>
			<scalar name='beta0'> 0.52834278765442966 </scalar>
			<vector name='beta' length='2'>
			 0.99404367451517039
			 -0.33749137082034469
			</vector>
			<vector name='c' length='2'>
			 0.4744881639087013
			 -0.1546855661067783
			</vector>
			<matrix name='SXresYres' rows='2' columns='2'>
			 -0.48368094623779467 -0.022259602902621568
			 0.30107813195039024 -0.00054551804076582468
			</matrix>
			<vector name='SSs2' length='2'>
			 0.52170972526406079
			 0.44892647438870786
			</vector>
			<vector name='SSYres' length='2'>
			 0.51860225233178703
			 -0.15150881123898938
			</vector>
			<matrix name='SSXres' rows='2' columns='2'>
			 -0.42980773517381343 -0.031996699442708214
			 0.30300520470742776 -0.099083046327530899
			</matrix>
			<matrix name='U' rows='2' columns='2'>
			 -0.8489612472786443 -0.99969983652721561
			 0.52845510747753077 -0.024499731579309271
			</matrix>
			<matrix name='P' rows='2' columns='2'>
			 -0.82384459089059225 -0.07127380822500462
			 0.58079270911437042 -0.22071107849553726
			</matrix>
			<vector name='H' length='2'>
			 0
			 0
			</vector>
			<vector name='r' length='2'>
			 0
			 0
			</vector>
			<matrix name='h' rows='2' columns='2'>
			 0 0
			 0 0
			</matrix>
			<matrix name='b' rows='2' columns='2'>
			 3.9120230054301461 3.9120230054301461
			 0 3.9120230054301461
			</matrix>
			<vector name='sum_w' length='2'>
			 10.093645732130781
			 10.093645732130781
			</vector>
			<vector name='sum_e_cv2' length='2'>
			 0
			 0
			</vector>
			<scalar name='sum_e2'> 0 </scalar>
			<scalar name='SSp'> 1.9079951090514646 </scalar>
			<vector name='n_data' length='2'>
			 62.033147080730004
			 62.033147080730004
			</vector>
			<integer name='trustworthy'> 1 </integer>
			<vector name='lambda' length='2'>
			 0.99900631608278634
			 0.99900631608278634
			</vector>
			<vector name='mean_x' length='2'>
			 0.44390572344768781
			 -0.15206140825687861
			</vector>
			<vector name='var_x' length='2'>
			 0.052269240226425373
			 0.049193607577902476
			</vector>
			<scalar name='w'> 0.0027836305222910911 </scalar>
			<vector name='s' length='2'>
			 0.73264114542851799
			 -0.045414329169174456
			</vector>
		</ReceptiveField>
		<ReceptiveField nReg='2'>
			<matrix name='D' rows='2' columns='2'>
			 20 0
			 0 20
			</matrix>
			<matrix name='M' rows='2' columns='2'>
			 4.4721359549995796 0
			 0 4.4721359549995796
			</matrix>
			<matrix name='alpha' rows='2' columns='2'>
			 50 50
			 50 50
			</matrix>
			<scalar name='beta0'> 0.065325685713473289 </scalar>
			<vector name='beta' length='2'>
			 0.5601683421851501
			 0.0043555221037802168
			</vector>
			<vector name='c' length='2'>
			 -0.66772875937185527
			 -0.77483994031695969
			</vector>
			<matrix name='SXresYres' rows='2' columns='2'>
			 0.1697690072862354 0.064753773711868676
			 0.038432851459638345 0.031020282982660921
			</matrix>
			<vector name='SSs2' length='2'>
			 0.25816534604059654
			 0.067338662544679517
			</vector>
			<vector name='SSYres' length='2'>
			 0.14461605390121657
			 0.0002932950331523486
			</vector>
			<matrix name='SSXres' rows='2' columns='2'>
			 0.24806593978583269 -0.01785818178363666
			 0.049497078994541893 0.090558329179691296
			</matrix>
			<matrix name='U' rows='2' columns='2'>
			 0.97531999780269174 0.90185709367151923
			 0.2207960640187169 0.43203446922017746
			</matrix>
			<matrix name='P' rows='2' columns='2'>
			 0.96088008553566395 -0.26519953187053091
			 0.19172627060007685 1.3448192428770831
			</matrix>
			<vector name='H' length='2'>
			 0
			 0
			</vector>
			<vector name='r' length='2'>
			 0
			 0
			</vector>
			<matrix name='h' rows='2' columns='2'>
			 0 0
			 0 0
			</matrix>
			<matrix name='b' rows='2' columns='2'>
			 3.9120230054301461 3.9120230054301461
			 0 3.9120230054301461
			</matrix>
			<vector name='sum_w' length='2'>
			 10.538999776677237
			 10.538999776677237
			</vector>
			<vector name='sum_e_cv2' length='2'>
			 0
			 0
			</vector>
			<scalar name='sum_e2'> 0 </scalar>
			<scalar name='SSp'> 2.7651701785013421 </scalar>
			<vector name='n_data' length='2'>
			 40.192695685582791
			 40.192695685582791
			</vector>
			<integer name='trustworthy'> 1 </integer>
			<vector name='lambda' length='2'>
			 0.9990040508925444
			 0.9990040508925444
			</vector>
			<vector name='mean_x' length='2'>
			 -0.64787177388404771
			 -0.78387498062138061
			</vector>
			<vector name='var_x' length='2'>
			 0.025701730350558553
			 0.026712095505429637
			</vector>
			<scalar name='w'> 0 </scalar>
			<vector name='s' length='2'>
			 -0.12439027294767957
			 0.18243057024837209
			</vector>
		</ReceptiveField>
		<ReceptiveField nReg='2'>
			<matrix name='D' rows='2' columns='2'>
			 20 0
			 0 20
			</matrix>
			<matrix name='M' rows='2' columns='2'>
			 4.4721359549995796 0
			 0 4.4721359549995796
			</matrix>
			<matrix name='alpha' rows='2' columns='2'>
			 50 50
			 50 50
			</matrix>
			<scalar name='beta0'> 0.70199760979494907 </scalar>
			<vector name='beta' length='2'>
			 1.0983088274619512
			 0.70436151326659024
			</vector>
			<vector name='c' length='2'>
			 0.13624140115878247
			 0.82614748124983461
			</vector>
			<matrix name='SXresYres' rows='2' columns='2'>
			 -0.37481958079566458 -0.082942410525965113
			 -0.039939311330530324 0.071121839359447742
			</matrix>
			<vector name='SSs2' length='2'>
			 0.30151840043705258
			 0.082182624327310314
			</vector>
			<vector name='SSYres' length='2'>
			 0.3311603208422223
			 0.057886277635403993
			</vector>
			<matrix name='SSXres' rows='2' columns='2'>
			 -0.29014769813311747 -0.050137011330087612
			 -0.094743748952834494 0.12389335534595167
			</matrix>
			<matrix name='U' rows='2' columns='2'>
			 -0.99437079045941568 -0.75912840192032038
			 -0.10595626966403004 0.6509409108343861
			</matrix>
			<matrix name='P' rows='2' columns='2'>
			 -0.96228852936519549 -0.61006826857227114
			 -0.31422211319608656 1.5075371023991546
			</matrix>
			<vector name='H' length='2'>
			 0
			 0
			</vector>
			<vector name='r' length='2'>
			 0
			 0
			</vector>
			<matrix name='h' rows='2' columns='2'>
			 0 0
			 0 0
			</matrix>
			<matrix name='b' rows='2' columns='2'>
			 3.9120230054301461 3.9120230054301461
			 0 3.9120230054301461
			</matrix>
			<vector name='sum_w' length='2'>
			 10.951029927191458
			 10.951029927191458
			</vector>
			<vector name='sum_e_cv2' length='2'>
			 0
			 0
			</vector>
			<scalar name='sum_e2'> 0 </scalar>
			<scalar name='SSp'> 2.0344068086916876 </scalar>
			<vector name='n_data' length='2'>
			 45.938258765696794
			 45.938258765696794
			</vector>
			<integer name='trustworthy'> 1 </integer>
			<vector name='lambda' length='2'>
			 0.99900464231413644
			 0.99900464231413644
			</vector>
			<vector name='mean_x' length='2'>
			 0.13762128956540795
			 0.78356131397747608
			</vector>
			<vector name='var_x' length='2'>
			 0.029649615973535933
			 0.022575567197395216
			</vector>
			<scalar name='w'> 0.047587241977176398 </scalar>
			<vector name='s' length='2'>
			 0.29946231760778985
			 -0.25700047658668462
			</vector>
		</ReceptiveField>
		<ReceptiveField nReg='2'>
			<matrix name='D' rows='2' columns='2'>
			 20 0
			 0 20
			</matrix>
			<matrix name='M' rows='2' columns='2'>
			 4.4721359549995796 0
			 0 4.4721359549995796
			</matrix>
			<matrix name='alpha' rows='2' columns='2'>
			 50 50
			 50 50
			</matrix>
			<scalar name='beta0'> 0.61097973309614362 </scalar>
			<vector name='beta' length='2'>
			 0.85555902547857254
			 -0.54020682365403461
			</vector>
			<vector name='c' length='2'>
			 0.95674204216077774
			 -0.012881220602742882
			</vector>
			<matrix name='SXresYres' rows='2' columns='2'>
			 0.1201764698477004 0.096752400285762388
			 0.059235602717803808 0.025755836109267995
			</matrix>
			<vector name='SSs2' length='2'>
			 0.057546804397682005
			 0.020179582398850784
			</vector>
			<vector name='SSYres' length='2'>
			 0.049234687889886851
			 -0.010901148110348046
			</vector>
			<matrix name='SSXres' rows='2' columns='2'>
			 0.046055027579130749 -0.0049597301476331538
			 0.052562115804603252 0.0021241544145312275
			</matrix>
			<matrix name='U' rows='2' columns='2'>
			 0.8969582101765714 0.96634625864392887
			 0.44211533472256043 0.25724484135718012
			</matrix>
			<matrix name='P' rows='2' columns='2'>
			 0.80030556103278339 -0.24577962267026932
			 0.91338027115056386 0.10526255561424289
			</matrix>
			<vector name='H' length='2'>
			 0
			 0
			</vector>
			<vector name='r' length='2'>
			 0
			 0
			</vector>
			<matrix name='h' rows='2' columns='2'>
			 0 0
			 0 0
			</matrix>
			<matrix name='b' rows='2' columns='2'>
			 3.9120230054301461 3.9120230054301461
			 0 3.9120230054301461
			</matrix>
			<vector name='sum_w' length='2'>
			 5.9430754674352704
			 5.9430754674352704
			</vector>
			<vector name='sum_e_cv2' length='2'>
			 0
			 0
			</vector>
			<scalar name='sum_e2'> 0 </scalar>
			<scalar name='SSp'> 0.45024204075256302 </scalar>
			<vector name='n_data' length='2'>
			 34.412818612815407
			 34.412818612815407
			</vector>
			<integer name='trustworthy'> 1 </integer>
			<vector name='lambda' length='2'>
			 0.99900345911597532
			 0.99900345911597532
			</vector>
			<vector name='mean_x' length='2'>
			 0.82008560217608539
			 -0.01613991642872728
			</vector>
			<vector name='var_x' length='2'>
			 0.014202751873365891
			 0.032927381002213291
			</vector>
			<scalar name='w'> 0 </scalar>
			<vector name='s' length='2'>
			 -0.1723254495895459
			 -0.10327344958250043
			</vector>
		</ReceptiveField>
		<ReceptiveField nReg='2'>
			<matrix name='D' rows='2' columns='2'>
			 20 0
			 0 20
			</matrix>
			<matrix name='M' rows='2' columns='2'>
			 4.4721359549995796 0
			 0 4.4721359549995796
			</matrix>
			<matrix name='alpha' rows='2' columns='2'>
			 50 50
			 50 50
			</matrix>
			<scalar name='beta0'> 0.21883913843938868 </scalar>
			<vector name='beta' length='2'>
			 0.94140897848899852
			 1.5251391859476759
			</vector>
			<vector name='c' length='2'>
			 -0.9395830808474519
			 0.26571882187220974
			</vector>
			<matrix name='SXresYres' rows='2' columns='2'>
			 0.029040993581962569 -0.0071399460627897824
			 -0.35907648433426076 -0.15802418458145404
			</matrix>
			<vector name='SSs2' length='2'>
			 0.30608240134510856
			 0.045122190972255526
			</vector>
			<vector name='SSYres' length='2'>
			 0.28814872078375831
			 0.068817621607601367
			</vector>
			<matrix name='SSXres' rows='2' columns='2'>
			 0.054864463453802435 0.027214754421514119
			 -0.27430131933848761 -0.052559381572138145
			</matrix>
			<matrix name='U' rows='2' columns='2'>
			 0.080613681590966255 -0.045136567120016298
			 -0.99674542102803265 -0.99898082579628134
			</matrix>
			<matrix name='P' rows='2' columns='2'>
			 0.17924736349654627 0.60313459597402463
			 -0.89616821526832025 -1.1648233483266706
			</matrix>
			<vector name='H' length='2'>
			 0
			 0
			</vector>
			<vector name='r' length='2'>
			 0
			 0
			</vector>
			<matrix name='h' rows='2' columns='2'>
			 0 0
			 0 0
			</matrix>
			<matrix name='b' rows='2' columns='2'>
			 3.9120230054301461 3.9120230054301461
			 0 3.9120230054301461
			</matrix>
			<vector name='sum_w' length='2'>
			 7.463332916048798
			 7.463332916048798
			</vector>
			<vector name='sum_e_cv2' length='2'>
			 0
			 0
			</vector>
			<scalar name='sum_e2'> 0 </scalar>
			<scalar name='SSp'> 1.9161661066118423 </scalar>
			<vector name='n_data' length='2'>
			 37.307061789841278
			 37.307061789841278
			</vector>
			<integer name='trustworthy'> 1 </integer>
			<vector name='lambda' length='2'>
			 0.99900375504864536
			 0.99900375504864536
			</vector>
			<vector name='mean_x' length='2'>
			 -0.81574505174753453
			 0.33848056791795417
			</vector>
			<vector name='var_x' length='2'>
			 0.018845037759087788
			 0.042248868321414751
			</vector>
			<scalar name='w'> 0.0010753556747375014 </scalar>
			<vector name='s' length='2'>
			 0.059681508608297594
			 -0.081281482904524013
			</vector>
		</ReceptiveField>
		<ReceptiveField nReg='2'>
			<matrix name='D' rows='2' columns='2'>
			 20 0
			 0 20
			</matrix>
			<matrix name='M' rows='2' columns='2'>
			 4.4721359549995796 0
			 0 4.4721359549995796
			</matrix>
			<matrix name='alpha' rows='2' columns='2'>
			 50 50
			 50 50
			</matrix>
			<scalar name='beta0'> 0.066437928491945644 </scalar>
			<vector name='beta' length='2'>
			 0.39605524916400603
			 0.086311711908707872
			</vector>
			<vector name='c' length='2'>
			 0.72734123884778756
			 -0.80450475511964847
			</vector>
			<matrix name='SXresYres' rows='2' columns='2'>
			 -0.088806557052285254 -0.01924469659132105
			 -0.0024561192315489576 -0.013452617044352216
			</matrix>
			<vector name='SSs2' length='2'>
			 0.20023396083181821
			 0.18759938663840037
			</vector>
			<vector name='SSYres' length='2'>
			 0.079303711248341596
			 0.016192024213783913
			</vector>
			<matrix name='SSXres' rows='2' columns='2'>
			 -0.18043057274676222 -0.065066524892788732
			 0.015676796970637789 -0.1874862867017425
			</matrix>
			<matrix name='U' rows='2' columns='2'>
			 -0.99961776559948545 -0.81960530899503015
			 -0.027646386705898258 -0.57292856227208733
			</matrix>
			<matrix name='P' rows='2' columns='2'>
			 -0.90109875466285461 -0.34683762062722029
			 0.078292398080289399 -0.99939711990169844
			</matrix>
			<vector name='H' length='2'>
			 0
			 0
			</vector>
			<vector name='r' length='2'>
			 0
			 0
			</vector>
			<matrix name='h' rows='2' columns='2'>
			 0 0
			 0 0
			</matrix>
			<matrix name='b' rows='2' columns='2'>
			 3.9120230054301461 3.9120230054301461
			 0 3.9120230054301461
			</matrix>
			<vector name='sum_w' length='2'>
			 5.4560340764448627
			 5.4560340764448627
			</vector>
			<vector name='sum_e_cv2' length='2'>
			 0
			 0
			</vector>
			<scalar name='sum_e2'> 0 </scalar>
			<scalar name='SSp'> 2.7717196099943306 </scalar>
			<vector name='n_data' length='2'>
			 29.5698641874888
			 29.5698641874888
			</vector>
			<integer name='trustworthy'> 1 </integer>
			<vector name='lambda' length='2'>
			 0.99900296569751756
			 0.99900296569751756
			</vector>
			<vector name='mean_x' length='2'>
			 0.66734768048931681
			 -0.72148083391244378
			</vector>
			<vector name='var_x' length='2'>
			 0.035925844628955685
			 0.032326773663411731
			</vector>
			<scalar name='w'> 0 </scalar>
			<vector name='s' length='2'>
			 -0.22088205793846863
			 -0.40263257511873629
			</vector>
		</ReceptiveField>
		<ReceptiveField nReg='2'>
			<matrix name='D' rows='2' columns='2'>
			 20 0
			 0 20
			</matrix>
			<matrix name='M' rows='2' columns='2'>
			 4.4721359549995796 0
			 0 4.4721359549995796
			</matrix>
			<matrix name='alpha' rows='2' columns='2'>
			 50 50
			 50 50
			</matrix>
			<scalar name='beta0'> 0.04003665344064828 </scalar>
			<vector name='beta' length='2'>
			 0.35906608411980984
			 0.28724559898528967
			</vector>
			<vector name='c' length='2'>
			 0.91575603125315053
			 0.79806909410791871
			</vector>
			<matrix name='SXresYres' rows='2' columns='2'>
			 -0.035711897312264991 -0.030863717470770866
			 -0.0048447233286494328 0.010020923026474522
			</matrix>
			<vector name='SSs2' length='2'>
			 0.073661273138671199
			 0.10272302477891761
			</vector>
			<vector name='SSYres' length='2'>
			 0.026449264897182401
			 0.029506736782200945
			</vector>
			<matrix name='SSXres' rows='2' columns='2'>
			 -0.050336242708064471 -0.088773051587888563
			 -0.017203422660737967 0.067016539767326994
			</matrix>
			<matrix name='U' rows='2' columns='2'>
			 -0.99092310038049214 -0.95112266995258976
			 -0.1344299413535279 0.30881332015030849
			</matrix>
			<matrix name='P' rows='2' columns='2'>
			 -0.68334744382307733 -0.86419818515807489
			 -0.2335477236233974 0.6524003738359655
			</matrix>
			<vector name='H' length='2'>
			 0
			 0
			</vector>
			<vector name='r' length='2'>
			 0
			 0
			</vector>
			<matrix name='h' rows='2' columns='2'>
			 0 0
			 0 0
			</matrix>
			<matrix name='b' rows='2' columns='2'>
			 3.9120230054301461 3.9120230054301461
			 0 3.9120230054301461
			</matrix>
			<vector name='sum_w' length='2'>
			 2.6279309662282904
			 2.6279309662282904
			</vector>
			<vector name='sum_e_cv2' length='2'>
			 0
			 0
			</vector>
			<scalar name='sum_e2'> 0 </scalar>
			<scalar name='SSp'> 1.3169524239780106 </scalar>
			<vector name='n_data' length='2'>
			 21.770856207731729
			 21.770856207731729
			</vector>
			<integer name='trustworthy'> 1 </integer>
			<vector name='lambda' length='2'>
			 0.99900217571462446
			 0.99900217571462446
			</vector>
			<vector name='mean_x' length='2'>
			 0.79522375598384432
			 0.75384936798379387
			</vector>
			<vector name='var_x' length='2'>
			 0.028726370671310501
			 0.02814338067532067
			</vector>
			<scalar name='w'> 0 </scalar>
			<vector name='s' length='2'>
			 0.41691152059455294
			 0.0047615648701889862
			</vector>
		</ReceptiveField>
		<ReceptiveField nReg='2'>
			<matrix name='D' rows='2' columns='2'>
			 20 0
			 0 20
			</matrix>
			<matrix name='M' rows='2' columns='2'>
			 4.4721359549995796 0
			 0 4.4721359549995796
			</matrix>
			<matrix name='alpha' rows='2' columns='2'>
			 50 50
			 50 50
			</matrix>
			<scalar name='beta0'> 0.15186298299754142 </scalar>
			<vector name='beta' length='2'>
			 1.1612102819656895
			 0.064936464715257242
			</vector>
			<vector name='c' length='2'>
			 -0.5401586941987464
			 0.74686662191573272
			</vector>
			<matrix name='SXresYres' rows='2' columns='2'>
			 0.34773162301199789 0.06788048572238603
			 -0.0064772228555596122 -0.01946837998226698
			</matrix>
			<vector name='SSs2' length='2'>
			 0.26484018867444814
			 0.17898999348740108
			</vector>
			<vector name='SSYres' length='2'>
			 0.30753515016650235
			 0.011622977396478744
			</vector>
			<matrix name='SSXres' rows='2' columns='2'>
			 0.25202473028222844 -0.0019008119000551507
			 0.010446832297292246 -0.058303608382143053
			</matrix>
			<matrix name='U' rows='2' columns='2'>
			 0.99982656117934632 0.96124682168263476
			 -0.018623843864332655 -0.27568922322976808
			</matrix>
			<matrix name='P' rows='2' columns='2'>
			 0.95161059786144109 -0.010619654557331144
			 0.039445796914658972 -0.32573669201371852
			</matrix>
			<vector name='H' length='2'>
			 0
			 0
			</vector>
			<vector name='r' length='2'>
			 0
			 0
			</vector>
			<matrix name='h' rows='2' columns='2'>
			 0 0
			 0 0
			</matrix>
			<matrix name='b' rows='2' columns='2'>
			 3.9120230054301461 3.9120230054301461
			 0 3.9120230054301461
			</matrix>
			<vector name='sum_w' length='2'>
			 5.9212261849355681
			 5.9212261849355681
			</vector>
			<vector name='sum_e_cv2' length='2'>
			 0
			 0
			</vector>
			<scalar name='sum_e2'> 0 </scalar>
			<scalar name='SSp'> 1.0748111877640456 </scalar>
			<vector name='n_data' length='2'>
			 35.378524832133209
			 35.378524832133209
			</vector>
			<integer name='trustworthy'> 1 </integer>
			<vector name='lambda' length='2'>
			 0.99900355777006378
			 0.99900355777006378
			</vector>
			<vector name='mean_x' length='2'>
			 -0.6078944588344859
			 0.66765193758103591
			</vector>
			<vector name='var_x' length='2'>
			 0.053333631707226055
			 0.029629427422044389
			</vector>
			<scalar name='w'> 0.030328146611590681 </scalar>
			<vector name='s' length='2'>
			 0.49823788167238509
			 0.11437293381317243
			</vector>
		</ReceptiveField>
		<ReceptiveField nReg='2'>
			<matrix name='D' rows='2' columns='2'>
			 20 0
			 0 20
			</matrix>
			<matrix name='M' rows='2' columns='2'>
			 4.4721359549995796 0
			 0 4.4721359549995796
			</matrix>
			<matrix name='alpha' rows='2' columns='2'>
			 50 50
			 50 50
			</matrix>
			<scalar name='beta0'> 0.25922681764496458 </scalar>
			<vector name='beta' length='2'>
			 0.95634899691112729
			 -0.28764619429725774
			</vector>
			<vector name='c' length='2'>
			 -0.93601917118366185
			 -0.30238275647167212
			</vector>
			<matrix name='SXresYres' rows='2' columns='2'>
			 -0.018230854402169348 -0.013614237761095738
			 0.18517182162515705 0.029001270781495603
			</matrix>
			<vector name='SSs2' length='2'>
			 0.15357974568780314
			 0.10307611839349673
			</vector>
			<vector name='SSYres' length='2'>
			 0.14687583573439655
			 -0.029649453178822907
			</vector>
			<matrix name='SSXres' rows='2' columns='2'>
			 0.021612343546214736 0.1314136670214853
			 0.16417864362683468 -0.059139690882821658
			</matrix>
			<matrix name='U' rows='2' columns='2'>
			 -0.097979997048441458 -0.42494285273535204
			 0.99518838426620893 0.9052201786908759
			</matrix>
			<matrix name='P' rows='2' columns='2'>
			 0.14072391804937809 1.2749186627285378
			 1.0690123420348474 -0.57374774879525237
			</matrix>
			<vector name='H' length='2'>
			 0
			 0
			</vector>
			<vector name='r' length='2'>
			 0
			 0
			</vector>
			<matrix name='h' rows='2' columns='2'>
			 0 0
			 0 0
			</matrix>
			<matrix name='b' rows='2' columns='2'>
			 3.9120230054301461 3.9120230054301461
			 0 3.9120230054301461
			</matrix>
			<vector name='sum_w' length='2'>
			 2.7449103800749475
			 2.7449103800749475
			</vector>
			<vector name='sum_e_cv2' length='2'>
			 0
			 0
			</vector>
			<scalar name='sum_e2'> 0 </scalar>
			<scalar name='SSp'> 1.6456166953050744 </scalar>
			<vector name='n_data' length='2'>
			 28.598380576960047
			 28.598380576960047
			</vector>
			<integer name='trustworthy'> 1 </integer>
			<vector name='lambda' length='2'>
			 0.99900286698421592
			 0.99900286698421592
			</vector>
			<vector name='mean_x' length='2'>
			 -0.75967876402694146
			 -0.35090447016638227
			</vector>
			<vector name='var_x' length='2'>
			 0.020525342939208754
			 0.071701460969957984
			</vector>
			<scalar name='w'> 0 </scalar>
			<vector name='s' length='2'>
			 0.52683100293496066
			 -0.1020303363636758
			</vector>
		</ReceptiveField>
		<ReceptiveField nReg='2'>
			<matrix name='D' rows='2' columns='2'>
			 20 0
			 0 20
			</matrix>
			<matrix name='M' rows='2' columns='2'>
			 4.4721359549995796 0
			 0 4.4721359549995796
			</matrix>
			<matrix name='alpha' rows='2' columns='2'>
			 50 50
			 50 50
			</matrix>
			<scalar name='beta0'> 0.84324720474192494 </scalar>
			<vector name='beta' length='2'>
			 2.6990755763192253
			 -0.26117371002158707
			</vector>
			<vector name='c' length='2'>
			 0.42236442929450413
			 0.40097708292477563
			</vector>
			<matrix name='SXresYres' rows='2' columns='2'>
			 5.3933430577679788e-06 5.393343057640696e-06
			 -5.5739763372733233e-05 -5.5739763372737353e-05
			</matrix>
			<vector name='SSs2' length='2'>
			 1.9982186142127117e-06
			 0.00021342026870978028
			</vector>
			<vector name='SSYres' length='2'>
			 5.3933430577679788e-06
			 -5.5739763372737353e-05
			</vector>
			<matrix name='SSXres' rows='2' columns='2'>
			 1.998118814102822e-06 -2.0650395995625262e-05
			 -2.0650395996651022e-05 0.0002134201689096704
			</matrix>
			<matrix name='U' rows='2' columns='2'>
			 0.096309553576555212 0.096309553574296339
			 -0.99535143034502371 -0.99535143034524221
			</matrix>
			<matrix name='P' rows='2' columns='2'>
			 0.9999500554598082 -0.096759300887708649
			 -10.334402777439433 0.99999953237754557
			</matrix>
			<vector name='H' length='2'>
			 0
			 0
			</vector>
			<vector name='r' length='2'>
			 0
			 0
			</vector>
			<matrix name='h' rows='2' columns='2'>
			 0 0
			 0 0
			</matrix>
			<matrix name='b' rows='2' columns='2'>
			 3.9120230054301461 3.9120230054301461
			 0 3.9120230054301461
			</matrix>
			<vector name='sum_w' length='2'>
			 0.09825702316445542
			 0.09825702316445542
			</vector>
			<vector name='sum_e_cv2' length='2'>
			 0
			 0
			</vector>
			<scalar name='sum_e2'> 0 </scalar>
			<scalar name='SSp'> 0.10582931054501958 </scalar>
			<vector name='n_data' length='2'>
			 1.9990000990998
			 1.9990000990998
			</vector>
			<integer name='trustworthy'> 0 </integer>
			<vector name='lambda' length='2'>
			 0.99900019799009998
			 0.99900019799009998
			</vector>
			<vector name='mean_x' length='2'>
			 -0.12190737959166982
			 0.39872400228025617
			</vector>
			<vector name='var_x' length='2'>
			 2.0335633522689943e-05
			 0.002172060195208761
			</vector>
			<scalar name='w'> 0.052915989065245528 </scalar>
			<vector name='s' length='2'>
			 0.063803988157148217
			 -0.59865159518830624
			</vector>
		</ReceptiveField>
	</SubModel>
</LWPR>
