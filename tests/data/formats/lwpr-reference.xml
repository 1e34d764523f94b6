<?xml version='1.0' encoding='US-ASCII' ?>
<LWPR nIn='2' nOut='1' kernel='Gaussian'>
	<integer name='n_data'> 400 </integer>
	<vector name='mean_x' length='2'>
	 0.050831848948195722
	 0.022184538078500814
	</vector>
	<vector name='var_x' length='2'>
	 0.28263604559354011
	 0.32404715379430377
	</vector>
	<integer name='diag_only'> 1 </integer>
	<integer name='update_D'> 1 </integer>
	<integer name='meta'> 0 </integer>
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
	 25 0
	 0 25
	</matrix>
	<matrix name='init_M' rows='2' columns='2'>
	 5 0
	 0 5
	</matrix>
	<scalar name='w_gen'> 0.10000000000000001 </scalar>
	<scalar name='w_prune'> 1 </scalar>
	<scalar name='init_lambda'> 0.999 </scalar>
	<scalar name='final_lambda'> 0.99999000000000005 </scalar>
	<scalar name='tau_lambda'> 0.99990000000000001 </scalar>
	<scalar name='init_S2'> 1e-10 </scalar>
	<scalar name='add_threshold'> 0.5 </scalar>
	<SubModel out_dim='0' numRFS='18'>
		<integer name='n_pruned'> 0 </integer>
		<ReceptiveField nReg='2'>
			<matrix name='D' rows='2' columns='2'>
			 25 0
			 0 25
			</matrix>
			<matrix name='M' rows='2' columns='2'>
			 5 0
			 0 5
			</matrix>
			<matrix name='alpha' rows='2' columns='2'>
			 50 50
			 50 50
			</matrix>
			<scalar name='beta0'> 0.050501054693760518 </scalar>
			<vector name='beta' length='2'>
			 0.49534424599407567
			 0.059054187693906253
			</vector>
			<vector name='c' length='2'>
			 -0.73224671197493474
			 -0.72718592726760556
			</vector>
			<matrix name='SXresYres' rows='2' columns='2'>
			 0.21344123339818927 0.005632044009485004
			 0.045138854412900907 0.027329399127257351
			</matrix>
			<vector name='SSs2' length='2'>
			 0.41204149375322258
			 0.31551312152116412
			</vector>
			<vector name='SSYres' length='2'>
			 0.20410238304146269
			 0.018632371098201077
			</vector>
			<matrix name='SSXres' rows='2' columns='2'>
			 0.41339206923276856 -0.038837951482492854
			 0.03310422986171753 0.3579711836767408
			</matrix>
			<matrix name='U' rows='2' columns='2'>
			 0.97836100204869314 0.20183867401457983
			 0.20690517071904466 0.97941878155977613
			</matrix>
			<matrix name='P' rows='2' columns='2'>
			 1.0032777657105447 -0.12309456828687762
			 0.080341980998506229 1.1345682929156045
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
			 15.041379338583122
			 15.041379338583122
			</vector>
			<vector name='sum_e_cv2' length='2'>
			 0
			 0
			</vector>
			<scalar name='sum_e2'> 0 </scalar>
			<scalar name='SSp'> 2.776707288401397 </scalar>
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
			 -0.70014269029871834
			 -0.67984918200837186
			</vector>
			<vector name='var_x' length='2'>
			 0.02831602524908948
			 0.026253242172490976
			</vector>
			<scalar name='w'> 0 </scalar>
			<vector name='s' length='2'>
			 -0.15716648345638023
			 0.37748971103061468
			</vector>
		</ReceptiveField>
		<ReceptiveField nReg='2'>
			<matrix name='D' rows='2' columns='2'>
			 25 0
			 0 25
			</matrix>
			<matrix name='M' rows='2' columns='2'>
			 5 0
			 0 5
			</matrix>
			<matrix name='alpha' rows='2' columns='2'>
			 50 50
			 50 50
			</matrix>
			<scalar name='beta0'> 0.17705036107587271 </scalar>
			<vector name='beta' length='2'>
			 1.2012453866313517
			 -0.91011026077063284
			</vector>
			<vector name='c' length='2'>
			 -0.95795154316654596
			 -0.29820377243416107
			</vector>
			<matrix name='SXresYres' rows='2' columns='2'>
			 0.13167963391929102 0.026708009134038365
			 0.40967864077293337 0.066724604336118001
			</matrix>
			<vector name='SSs2' length='2'>
			 0.32400308177316017
			 0.077864556457964418
			</vector>
			<vector name='SSYres' length='2'>
			 0.38920720723434926
			 -0.070865331782747662
			</vector>
			<matrix name='SSXres' rows='2' columns='2'>
			 0.071098358308177192 -0.00031240609503299248
			 0.32352303739830557 -0.054487652685950273
			</matrix>
			<matrix name='U' rows='2' columns='2'>
			 0.30600331173459461 0.37160857704465328
			 0.95203044762626188 0.92838950094604589
			</matrix>
			<matrix name='P' rows='2' columns='2'>
			 0.21943729028464706 -0.004012173307654382
			 0.99851839565158618 -0.69977477769831908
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
			 10.570597943971734
			 10.570597943971734
			</vector>
			<vector name='sum_e_cv2' length='2'>
			 0
			 0
			</vector>
			<scalar name='sum_e2'> 0 </scalar>
			<scalar name='SSp'> 1.9358705423501115 </scalar>
			<vector name='n_data' length='2'>
			 71.37518519649295
			 71.37518519649295
			</vector>
			<integer name='trustworthy'> 1 </integer>
			<vector name='lambda' length='2'>
			 0.9990072993241641
			 0.9990072993241641
			</vector>
			<vector name='mean_x' length='2'>
			 -0.82271394822764121
			 -0.32914257646911005
			</vector>
			<vector name='var_x' length='2'>
			 0.013673215245924731
			 0.032995948823785003
			</vector>
			<scalar name='w'> 0 </scalar>
			<vector name='s' length='2'>
			 0.42877859297884979
			 0.014676947930815365
			</vector>
		</ReceptiveField>
		<ReceptiveField nReg='2'>
			<matrix name='D' rows='2' columns='2'>
			 25 0
			 0 25
			</matrix>
			<matrix name='M' rows='2' columns='2'>
			 5 0
			 0 5
			</matrix>
			<matrix name='alpha' rows='2' columns='2'>
			 50 50
			 50 50
			</matrix>
			<scalar name='beta0'> 0.76897665243413882 </scalar>
			<vector name='beta' length='2'>
			 0.19077959687758517
			 0.32874204964668718
			</vector>
			<vector name='c' length='2'>
			 -0.0584957350195352
			 -0.85114991985766664
			</vector>
			<matrix name='SXresYres' rows='2' columns='2'>
			 0.23896404166904706 0.16467609272436029
			 -0.01725461436320213 -0.052544356160878325
			</matrix>
			<vector name='SSs2' length='2'>
			 0.55501048349532889
			 0.16286459406464202
			</vector>
			<vector name='SSYres' length='2'>
			 0.10588467630407247
			 0.053540440467686093
			</vector>
			<matrix name='SSXres' rows='2' columns='2'>
			 0.49031861352000244 -0.038326390197275614
			 0.15490103277767292 0.024934427252463573
			</matrix>
			<matrix name='U' rows='2' columns='2'>
			 0.99740330318483539 0.95267905505175676
			 -0.072018405952779335 -0.30397798944280829
			</matrix>
			<matrix name='P' rows='2' columns='2'>
			 0.88344027383426726 -0.23532671675750239
			 0.27909568807086615 0.1530991275032248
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
			 18.616489399702797
			 18.616489399702797
			</vector>
			<vector name='sum_e_cv2' length='2'>
			 0
			 0
			</vector>
			<scalar name='sum_e2'> 0 </scalar>
			<scalar name='SSp'> 1.5050783839193673 </scalar>
			<vector name='n_data' length='2'>
			 97.048843846332588
			 97.048843846332588
			</vector>
			<integer name='trustworthy'> 1 </integer>
			<vector name='lambda' length='2'>
			 0.99901004717466602
			 0.99901004717466602
			</vector>
			<vector name='mean_x' length='2'>
			 -0.048990289310622638
			 -0.76360136237280407
			</vector>
			<vector name='var_x' length='2'>
			 0.032178723820891181
			 0.024380618199462963
			</vector>
			<scalar name='w'> 0.8770781290462899 </scalar>
			<vector name='s' length='2'>
			 0.082226377352361074
			 0.051615824478875756
			</vector>
		</ReceptiveField>
		<ReceptiveField nReg='2'>
			<matrix name='D' rows='2' columns='2'>
			 25.249767351829547 0
			 0 25.207163851112981
			</matrix>
			<matrix name='M' rows='2' columns='2'>
			 5.0249146611489381 0
			 0 5.0206736451509153
			</matrix>
			<matrix name='alpha' rows='2' columns='2'>
			 50 50
			 50 50
			</matrix>
			<scalar name='beta0'> 0.15716993844164309 </scalar>
			<vector name='beta' length='2'>
			 0.93692555335969607
			 0.043998405040257343
			</vector>
			<vector name='c' length='2'>
			 0.57930393901296706
			 -0.55673265201320743
			</vector>
			<matrix name='SXresYres' rows='2' columns='2'>
			 -0.63138981972907526 -0.037034533672670525
			 0.3158884279161161 -0.032484492977987944
			</matrix>
			<vector name='SSs2' length='2'>
			 0.70247622530438802
			 0.35118692042824806
			</vector>
			<vector name='SSYres' length='2'>
			 0.65816792611534436
			 0.015451664369842683
			</vector>
			<matrix name='SSXres' rows='2' columns='2'>
			 -0.6138876297083472 -0.21107980481508448
			 0.3497073388779216 -0.36392079697771768
			</matrix>
			<matrix name='U' rows='2' columns='2'>
			 -0.89431752245024343 -0.75177863581587567
			 0.44743286539821608 -0.659415561486701
			</matrix>
			<matrix name='P' rows='2' columns='2'>
			 -0.87389096967992796 -0.60104688568038733
			 0.49782088885127873 -1.0362595410271589
			</matrix>
			<vector name='H' length='2'>
			 -0.0010869677186818051
			 -0.0028775454745055447
			</vector>
			<vector name='r' length='2'>
			 0.00026699753942237465
			 0.00024218962625515838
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
			 19.518470064502576
			 19.518470064502576
			</vector>
			<vector name='sum_e_cv2' length='2'>
			 0.046309582153537358
			 0.047953302177716386
			</vector>
			<scalar name='sum_e2'> 0.043885151533172163 </scalar>
			<scalar name='SSp'> 2.3890813621533642 </scalar>
			<vector name='n_data' length='2'>
			 114.96036496979008
			 114.96036496979008
			</vector>
			<integer name='trustworthy'> 1 </integer>
			<vector name='lambda' length='2'>
			 0.99901200521952371
			 0.99901200521952371
			</vector>
			<vector name='mean_x' length='2'>
			 0.57464614524507562
			 -0.59257805241637962
			</vector>
			<vector name='var_x' length='2'>
			 0.036331565846868308
			 0.035482538220000442
			</vector>
			<scalar name='w'> 0.0040305953959421511 </scalar>
			<vector name='s' length='2'>
			 0.35000730390564261
			 0.5117230823937593
			</vector>
		</ReceptiveField>
		<ReceptiveField nReg='2'>
			<matrix name='D' rows='2' columns='2'>
			 26.446648469806323 0
			 0 27.748542364303159
			</matrix>
			<matrix name='M' rows='2' columns='2'>
			 5.1426305009991067 0
			 0 5.2676885219518397
			</matrix>
			<matrix name='alpha' rows='2' columns='2'>
			 50 50
			 50 50
			</matrix>
			<scalar name='beta0'> 0.60365237761978419 </scalar>
			<vector name='beta' length='2'>
			 0.83727101215322675
			 0.10199336917607403
			</vector>
			<vector name='c' length='2'>
			 0.49798156300998442
			 -0.083750897556795323
			</vector>
			<matrix name='SXresYres' rows='2' columns='2'>
			 -0.83154803389285681 -0.10458788165171688
			 0.093633868517823002 -0.029658726480269515
			</matrix>
			<vector name='SSs2' length='2'>
			 0.88202822514213541
			 0.16752032881094966
			</vector>
			<vector name='SSYres' length='2'>
			 0.73849666481246989
			 0.017085962740912501
			</vector>
			<matrix name='SSXres' rows='2' columns='2'>
			 -0.85465740684397884 -0.10573561925747192
			 0.15038711353459572 -0.25934291285301503
			</matrix>
			<matrix name='U' rows='2' columns='2'>
			 -0.99372006440729221 -0.96206519657499201
			 0.11189474337236394 -0.27281964287624533
			</matrix>
			<matrix name='P' rows='2' columns='2'>
			 -0.96896831924653448 -0.63118082448845281
			 0.17050147517712533 -1.5481280074711956
			</matrix>
			<vector name='H' length='2'>
			 0.00013186795151743768
			 -0.0032362145700478339
			</vector>
			<vector name='r' length='2'>
			 0.0026900540261992289
			 0.00046120429804348963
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
			 21.449690249211564
			 21.449690249211564
			</vector>
			<vector name='sum_e_cv2' length='2'>
			 0.4281010265714289
			 0.44970708757122124
			</vector>
			<scalar name='sum_e2'> 0.40227072499508959 </scalar>
			<scalar name='SSp'> 1.3963497905591844 </scalar>
			<vector name='n_data' length='2'>
			 154.85633807027659
			 154.85633807027659
			</vector>
			<integer name='trustworthy'> 1 </integer>
			<vector name='lambda' length='2'>
			 0.99901649388809943
			 0.99901649388809943
			</vector>
			<vector name='mean_x' length='2'>
			 0.45245364139273508
			 -0.043794494624340582
			</vector>
			<vector name='var_x' length='2'>
			 0.042677285702519573
			 0.037232028839196796
			</vector>
			<scalar name='w'> 0 </scalar>
			<vector name='s' length='2'>
			 -0.048907790844381974
			 -0.09260458285216594
			</vector>
		</ReceptiveField>
		<ReceptiveField nReg='2'>
			<matrix name='D' rows='2' columns='2'>
			 25 0
			 0 25
			</matrix>
			<matrix name='M' rows='2' columns='2'>
			 5 0
			 0 5
			</matrix>
			<matrix name='alpha' rows='2' columns='2'>
			 50 50
			 50 50
			</matrix>
			<scalar name='beta0'> 0.1370508917035039 </scalar>
			<vector name='beta' length='2'>
			 0.89270576978804461
			 -0.028831035658973044
			</vector>
			<vector name='c' length='2'>
			 -0.86176209609094778
			 0.38952182998269191
			</vector>
			<matrix name='SXresYres' rows='2' columns='2'>
			 0.0562559935367411 0.0098349080301492649
			 -0.24687710590846318 -0.028747599043712539
			</matrix>
			<vector name='SSs2' length='2'>
			 0.25979862307458806
			 0.1190660647780423
			</vector>
			<vector name='SSYres' length='2'>
			 0.23192372980167419
			 -0.0034327979593893315
			</vector>
			<matrix name='SSXres' rows='2' columns='2'>
			 0.037374234281351365 0.037894184557757213
			 -0.26188510009192878 -0.0073730427838163901
			</matrix>
			<matrix name='U' rows='2' columns='2'>
			 0.22217521372278973 0.32369366309141739
			 -0.97500675608286569 -0.94616193776459856
			</matrix>
			<matrix name='P' rows='2' columns='2'>
			 0.14385847715067082 0.31826183747987208
			 -1.0080311319307558 -0.061923964628888099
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
			 11.52059208371181
			 11.52059208371181
			</vector>
			<vector name='sum_e_cv2' length='2'>
			 0
			 0
			</vector>
			<scalar name='sum_e2'> 0 </scalar>
			<scalar name='SSp'> 0.96087391717427739 </scalar>
			<vector name='n_data' length='2'>
			 76.936352939409318
			 76.936352939409318
			</vector>
			<integer name='trustworthy'> 1 </integer>
			<vector name='lambda' length='2'>
			 0.99900788879718438
			 0.99900788879718438
			</vector>
			<vector name='mean_x' length='2'>
			 -0.72690590678016898
			 0.3491301483755363
			</vector>
			<vector name='var_x' length='2'>
			 0.017697090307795385
			 0.026359676471065459
			</vector>
			<scalar name='w'> 0 </scalar>
			<vector name='s' length='2'>
			 0.41303084608781837
			 0.020102075139267303
			</vector>
		</ReceptiveField>
		<ReceptiveField nReg='2'>
			<matrix name='D' rows='2' columns='2'>
			 25 0
			 0 25
			</matrix>
			<matrix name='M' rows='2' columns='2'>
			 5 0
			 0 5
			</matrix>
			<matrix name='alpha' rows='2' columns='2'>
			 50 50
			 50 50
			</matrix>
			<scalar name='beta0'> 0.36443863845023816 </scalar>
			<vector name='beta' length='2'>
			 1.494990453709274
			 -0.039306095561556599
			</vector>
			<vector name='c' length='2'>
			 -0.43347023864154277
			 0.77060911350101313
			</vector>
			<matrix name='SXresYres' rows='2' columns='2'>
			 1.0325473274870343 0.041272659318722704
			 0.034749013922551253 0.011307855564271798
			</matrix>
			<vector name='SSs2' length='2'>
			 0.64242739467203291
			 0.20603494803866274
			</vector>
			<vector name='SSYres' length='2'>
			 0.96042282223600939
			 -0.0080984293566280265
			</vector>
			<matrix name='SSXres' rows='2' columns='2'>
			 0.64643667802176619 0.0077847427074368928
			 0.017447529134120187 0.32252821931822062
			</matrix>
			<matrix name='U' rows='2' columns='2'>
			 0.99943419558722069 0.96445663325304409
			 0.033634635287524139 0.26424118258553719
			</matrix>
			<matrix name='P' rows='2' columns='2'>
			 1.0062408349690317 0.037783603129193766
			 0.027158756427296135 1.5654053954851279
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
			 18.565272757090018
			 18.565272757090018
			</vector>
			<vector name='sum_e_cv2' length='2'>
			 0
			 0
			</vector>
			<scalar name='sum_e2'> 0 </scalar>
			<scalar name='SSp'> 1.8266240901865474 </scalar>
			<vector name='n_data' length='2'>
			 100.65924147338711
			 100.65924147338711
			</vector>
			<integer name='trustworthy'> 1 </integer>
			<vector name='lambda' length='2'>
			 0.99901043909700304
			 0.99901043909700304
			</vector>
			<vector name='mean_x' length='2'>
			 -0.36629116191265154
			 0.7440244299383526
			</vector>
			<vector name='var_x' length='2'>
			 0.035612989044228167
			 0.032213454975326322
			</vector>
			<scalar name='w'> 0 </scalar>
			<vector name='s' length='2'>
			 0.3292199353965074
			 -0.046575076229095659
			</vector>
		</ReceptiveField>
		<ReceptiveField nReg='2'>
			<matrix name='D' rows='2' columns='2'>
			 25 0
			 0 25
			</matrix>
			<matrix name='M' rows='2' columns='2'>
			 5 0
			 0 5
			</matrix>
			<matrix name='alpha' rows='2' columns='2'>
			 50 50
			 50 50
			</matrix>
			<scalar name='beta0'> 0.2412444223542432 </scalar>
			<vector name='beta' length='2'>
			 1.2925172776636427
			 0.085473849636069882
			</vector>
			<vector name='c' length='2'>
			 0.99784061300173632
			 0.21740825697870592
			</vector>
			<matrix name='SXresYres' rows='2' columns='2'>
			 0.0098076875818976818 0.049817149087357515
			 -0.60102993644614899 -0.058929630803204472
			</matrix>
			<vector name='SSs2' length='2'>
			 0.41853995282959727
			 0.09610730182698346
			</vector>
			<vector name='SSYres' length='2'>
			 0.54097012042478043
			 0.0082146610652879676
			</vector>
			<matrix name='SSXres' rows='2' columns='2'>
			 -0.018485289219508674 0.12102855037377495
			 -0.42122970976294555 -0.037681917606800043
			</matrix>
			<matrix name='U' rows='2' columns='2'>
			 0.016315962724913171 0.64559187167035459
			 -0.99986688582048722 -0.76368261420119288
			</matrix>
			<matrix name='P' rows='2' columns='2'>
			 -0.044166128214370742 1.2593065050526111
			 -1.0064265237169447 -0.39208173458700019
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
			 14.079262058489356
			 14.079262058489356
			</vector>
			<vector name='sum_e_cv2' length='2'>
			 0
			 0
			</vector>
			<scalar name='sum_e2'> 0 </scalar>
			<scalar name='SSp'> 2.9485661503235203 </scalar>
			<vector name='n_data' length='2'>
			 83.383001358119316
			 83.383001358119316
			</vector>
			<integer name='trustworthy'> 1 </integer>
			<vector name='lambda' length='2'>
			 0.99900857606881766
			 0.99900857606881766
			</vector>
			<vector name='mean_x' length='2'>
			 0.85059789830991639
			 0.23375706869086474
			</vector>
			<vector name='var_x' length='2'>
			 0.014416655287479161
			 0.032084271907007092
			</vector>
			<scalar name='w'> 0 </scalar>
			<vector name='s' length='2'>
			 0.039898151551406302
			 -0.20340368754381175
			</vector>
		</ReceptiveField>
		<ReceptiveField nReg='2'>
			<matrix name='D' rows='2' columns='2'>
			 29.090759890567924 0
			 0 27.127430072912819
			</matrix>
			<matrix name='M' rows='2' columns='2'>
			 5.3935850684463968 0
			 0 5.208399953240229
			</matrix>
			<matrix name='alpha' rows='2' columns='2'>
			 50 50
			 50 50
			</matrix>
			<scalar name='beta0'> 0.97794233459725322 </scalar>
			<vector name='beta' length='2'>
			 0.38431212512313789
			 0.24235914134763692
			</vector>
			<vector name='c' length='2'>
			 -0.011377435908923372
			 0.10157322278472525
			</vector>
			<matrix name='SXresYres' rows='2' columns='2'>
			 0.065224891680558228 0.070198380285842327
			 -0.47500651363078544 -0.13143419881076587
			</matrix>
			<vector name='SSs2' length='2'>
			 1.0393344748719942
			 0.35875375955116334
			</vector>
			<vector name='SSYres' length='2'>
			 0.39942884075179663
			 0.086947253120056536
			</vector>
			<matrix name='SSXres' rows='2' columns='2'>
			 -0.035848919466461793 0.5178184078053838
			 -0.95337705322950461 -0.11117971101014737
			</matrix>
			<matrix name='U' rows='2' columns='2'>
			 0.13603717389647116 0.47111138270162034
			 -0.99070373337252604 -0.88207372996193878
			</matrix>
			<matrix name='P' rows='2' columns='2'>
			 -0.034492187388354453 1.4433811326555188
			 -0.91729570824341589 -0.30990535443933537
			</matrix>
			<vector name='H' length='2'>
			 -0.041168056191234197
			 -0.031623566092408767
			</vector>
			<vector name='r' length='2'>
			 0.0023374894544654586
			 0.00096854545543129274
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
			 31.300805105953192
			 31.300805105953192
			</vector>
			<vector name='sum_e_cv2' length='2'>
			 0.58922574034374742
			 0.6203466854519738
			</vector>
			<scalar name='sum_e2'> 0.57884771767450738 </scalar>
			<scalar name='SSp'> 3.512340831693431 </scalar>
			<vector name='n_data' length='2'>
			 174.14799766249334
			 174.14799766249334
			</vector>
			<integer name='trustworthy'> 1 </integer>
			<vector name='lambda' length='2'>
			 0.99901873049091017
			 0.99901873049091017
			</vector>
			<vector name='mean_x' length='2'>
			 0.0079729850526218081
			 0.085418581102533697
			</vector>
			<vector name='var_x' length='2'>
			 0.031752046821882964
			 0.033209059571170631
			</vector>
			<scalar name='w'> 0 </scalar>
			<vector name='s' length='2'>
			 0.031511083261136538
			 -0.14903851406452673
			</vector>
		</ReceptiveField>
		<ReceptiveField nReg='2'>
			<matrix name='D' rows='2' columns='2'>
			 25 0
			 0 25
			</matrix>
			<matrix name='M' rows='2' columns='2'>
			 5 0
			 0 5
			</matrix>
			<matrix name='alpha' rows='2' columns='2'>
			 50 50
			 50 50
			</matrix>
			<scalar name='beta0'> 0.034993739552340968 </scalar>
			<vector name='beta' length='2'>
			 0.22822820040340752
			 0.1246286288125302
			</vector>
			<vector name='c' length='2'>
			 0.84773838579837091
			 -0.95121077524936126
			</vector>
			<matrix name='SXresYres' rows='2' columns='2'>
			 -0.046141609303853824 -0.010614383665698163
			 -0.0060332326404280746 0.0051547703838912837
			</matrix>
			<vector name='SSs2' length='2'>
			 0.18316573691474911
			 0.056702701192919071
			</vector>
			<vector name='SSYres' length='2'>
			 0.041803586511617176
			 0.007066779899640125
			</vector>
			<matrix name='SSXres' rows='2' columns='2'>
			 -0.17584392271132065 -0.025738374414170657
			 -0.037933180354115623 0.043883339645466014
			</matrix>
			<matrix name='U' rows='2' columns='2'>
			 -0.99155967715149995 -0.89953438147914999
			 -0.12965109581956216 0.43684997028376155
			</matrix>
			<matrix name='P' rows='2' columns='2'>
			 -0.9600262891588931 -0.45391795933321105
			 -0.20709757727107486 0.77391973790035395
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
			 9.3702477603983265
			 9.3702477603983265
			</vector>
			<vector name='sum_e_cv2' length='2'>
			 0
			 0
			</vector>
			<scalar name='sum_e2'> 0 </scalar>
			<scalar name='SSp'> 1.7672649609157176 </scalar>
			<vector name='n_data' length='2'>
			 44.983037410598378
			 44.983037410598378
			</vector>
			<integer name='trustworthy'> 1 </integer>
			<vector name='lambda' length='2'>
			 0.99900454376851322
			 0.99900454376851322
			</vector>
			<vector name='mean_x' length='2'>
			 0.73168192403533028
			 -0.7981888262692487
			</vector>
			<vector name='var_x' length='2'>
			 0.019477871639001849
			 0.01211791533473195
			</vector>
			<scalar name='w'> 0 </scalar>
			<vector name='s' length='2'>
			 0.17099301094658909
			 0.21113036356324641
			</vector>
		</ReceptiveField>
		<ReceptiveField nReg='2'>
			<matrix name='D' rows='2' columns='2'>
			 26.010101440015909 0
			 0 25.796784679076502
			</matrix>
			<matrix name='M' rows='2' columns='2'>
			 5.1000099450899024 0
			 0 5.079053521974001
			</matrix>
			<matrix name='alpha' rows='2' columns='2'>
			 50 50
			 50 50
			</matrix>
			<scalar name='beta0'> 0.24676998811342488 </scalar>
			<vector name='beta' length='2'>
			 1.1393323402429811
			 0.1949840559527441
			</vector>
			<vector name='c' length='2'>
			 0.49841840479797361
			 0.52711317133957358
			</vector>
			<matrix name='SXresYres' rows='2' columns='2'>
			 -1.0740192417383712 -0.08443273416432702
			 -0.27456904087486189 0.039072338281276313
			</matrix>
			<vector name='SSs2' length='2'>
			 0.89579592453653001
			 0.36145133430119003
			</vector>
			<vector name='SSYres' length='2'>
			 1.0206092670823297
			 0.070477247191577247
			</vector>
			<matrix name='SSXres' rows='2' columns='2'>
			 -0.85043883831873623 -0.17860271517161821
			 -0.26133227048690205 0.49174019127121299
			</matrix>
			<matrix name='U' rows='2' columns='2'>
			 -0.968841693051539 -0.9075361103058841
			 -0.24768079014131747 0.41997405692597983
			</matrix>
			<matrix name='P' rows='2' columns='2'>
			 -0.94936671961165631 -0.49412658973003604
			 -0.29173192613274174 1.3604603015836592
			</matrix>
			<vector name='H' length='2'>
			 -0.024545839347735635
			 -0.0026600917635243963
			</vector>
			<vector name='r' length='2'>
			 0.00087568183968547632
			 0.00010469201247929199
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
			 21.871567278076562
			 21.871567278076562
			</vector>
			<vector name='sum_e_cv2' length='2'>
			 0.11553995275345955
			 0.11654976643051965
			</vector>
			<scalar name='sum_e2'> 0.11073247028736317 </scalar>
			<scalar name='SSp'> 1.5238183287492868 </scalar>
			<vector name='n_data' length='2'>
			 142.04198115346674
			 142.04198115346674
			</vector>
			<integer name='trustworthy'> 1 </integer>
			<vector name='lambda' length='2'>
			 0.99901503246006151
			 0.99901503246006151
			</vector>
			<vector name='mean_x' length='2'>
			 0.50707828304644531
			 0.48009825315155863
			</vector>
			<vector name='var_x' length='2'>
			 0.040690736277982323
			 0.039460513880608034
			</vector>
			<scalar name='w'> 0 </scalar>
			<vector name='s' length='2'>
			 0.052089815944311085
			 -0.17976436799584039
			</vector>
		</ReceptiveField>
		<ReceptiveField nReg='2'>
			<matrix name='D' rows='2' columns='2'>
			 26.172041583900423 0
			 0 27.497744993443455
			</matrix>
			<matrix name='M' rows='2' columns='2'>
			 5.1158617635644168 0
			 0 5.2438292300039153
			</matrix>
			<matrix name='alpha' rows='2' columns='2'>
			 50 50
			 50 50
			</matrix>
			<scalar name='beta0'> 0.67145457888334847 </scalar>
			<vector name='beta' length='2'>
			 1.1543458754265401
			 0.089396157072321153
			</vector>
			<vector name='c' length='2'>
			 -0.42468308510339825
			 -0.17951553108841933
			</vector>
			<matrix name='SXresYres' rows='2' columns='2'>
			 0.73518485150557766 -0.013826793200960566
			 0.6219314596928085 0.087123047019962166
			</matrix>
			<vector name='SSs2' length='2'>
			 0.75932086972189616
			 0.55564567771071327
			</vector>
			<vector name='SSYres' length='2'>
			 0.87651891408876403
			 0.049672588281183261
			</vector>
			<matrix name='SSXres' rows='2' columns='2'>
			 0.59834892827748032 -0.40703224393472293
			 0.46551902783314197 0.5094940745369072
			</matrix>
			<matrix name='U' rows='2' columns='2'>
			 0.76346208179193065 -0.15674253328810586
			 0.64585265321583329 0.987639498125924
			</matrix>
			<matrix name='P' rows='2' columns='2'>
			 0.78800537708996155 -0.73253920666082606
			 0.61307287392698673 0.91694058817490876
			</matrix>
			<vector name='H' length='2'>
			 0.062680610265107184
			 0.030508740962488338
			</vector>
			<vector name='r' length='2'>
			 0.0026828019565301002
			 0.0010737745029221657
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
			 21.966557639325348
			 21.966557639325348
			</vector>
			<vector name='sum_e_cv2' length='2'>
			 0.38177791748861334
			 0.38238919470968818
			</vector>
			<scalar name='sum_e2'> 0.35569572481658396 </scalar>
			<scalar name='SSp'> 2.6869873324775413 </scalar>
			<vector name='n_data' length='2'>
			 140.31929098696654
			 140.31929098696654
			</vector>
			<integer name='trustworthy'> 1 </integer>
			<vector name='lambda' length='2'>
			 0.99901483743730057
			 0.99901483743730057
			</vector>
			<vector name='mean_x' length='2'>
			 -0.39196926054899806
			 -0.13985737623801484
			</vector>
			<vector name='var_x' length='2'>
			 0.035845883304473011
			 0.034585625713616737
			</vector>
			<scalar name='w'> 0 </scalar>
			<vector name='s' length='2'>
			 0.05994015400685937
			 0.10868150367040245
			</vector>
		</ReceptiveField>
		<ReceptiveField nReg='2'>
			<matrix name='D' rows='2' columns='2'>
			 25 0
			 0 25
			</matrix>
			<matrix name='M' rows='2' columns='2'>
			 5 0
			 0 5
			</matrix>
			<matrix name='alpha' rows='2' columns='2'>
			 50 50
			 50 50
			</matrix>
			<scalar name='beta0'> 0.014529430971055017 </scalar>
			<vector name='beta' length='2'>
			 0.1088955225489049
			 -0.049854607052621541
			</vector>
			<vector name='c' length='2'>
			 -0.93557542326479193
			 0.88269039431680318
			</vector>
			<matrix name='SXresYres' rows='2' columns='2'>
			 0.012493905326147586 0.0029612484464391913
			 -0.0042949751043467295 0.0023867564027583448
			</matrix>
			<vector name='SSs2' length='2'>
			 0.10148543258491595
			 0.033323037443018157
			</vector>
			<vector name='SSYres' length='2'>
			 0.011051309212436083
			 -0.0016613069375214647
			</vector>
			<matrix name='SSXres' rows='2' columns='2'>
			 0.087688019090900446 -0.0080688460837164827
			 -0.052270564484156873 -0.01328753075244438
			</matrix>
			<matrix name='U' rows='2' columns='2'>
			 0.94568205823566298 0.7785860938922361
			 -0.325092978594063 0.6275378031621921
			</matrix>
			<matrix name='P' rows='2' columns='2'>
			 0.86404537929647396 -0.24214017397165777
			 -0.51505485223626057 -0.39874908687918492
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
			 5.6022386975434442
			 5.6022386975434442
			</vector>
			<vector name='sum_e_cv2' length='2'>
			 0
			 0
			</vector>
			<scalar name='sum_e2'> 0 </scalar>
			<scalar name='SSp'> 1.5545402962349515 </scalar>
			<vector name='n_data' length='2'>
			 38.269894817883269
			 38.269894817883269
			</vector>
			<integer name='trustworthy'> 1 </integer>
			<vector name='lambda' length='2'>
			 0.99900385367314049
			 0.99900385367314049
			</vector>
			<vector name='mean_x' length='2'>
			 -0.81301414537068706
			 0.88778661973405248
			</vector>
			<vector name='var_x' length='2'>
			 0.016123896590564606
			 0.019261219422840353
			</vector>
			<scalar name='w'> 0 </scalar>
			<vector name='s' length='2'>
			 0.2029986990690372
			 -0.40106956572965607
			</vector>
		</ReceptiveField>
		<ReceptiveField nReg='2'>
			<matrix name='D' rows='2' columns='2'>
			 25 0
			 0 25
			</matrix>
			<matrix name='M' rows='2' columns='2'>
			 5 0
			 0 5
			</matrix>
			<matrix name='alpha' rows='2' columns='2'>
			 50 50
			 50 50
			</matrix>
			<scalar name='beta0'> 0.50379964394846621 </scalar>
			<vector name='beta' length='2'>
			 1.5257273532977695
			 0.29473621714538262
			</vector>
			<vector name='c' length='2'>
			 0.31186682507447938
			 0.97961911699611171
			</vector>
			<matrix name='SXresYres' rows='2' columns='2'>
			 -0.78863724934843127 -0.033825251910968065
			 0.014342444421166433 0.019879983891727258
			</matrix>
			<vector name='SSs2' length='2'>
			 0.48681354359444717
			 0.061750545553323925
			</vector>
			<vector name='SSYres' length='2'>
			 0.74274473941786423
			 0.018200122203050319
			</vector>
			<matrix name='SSXres' rows='2' columns='2'>
			 -0.49051015741473908 -0.010029771680311748
			 0.0036838589848887174 0.090144676987023234
			</matrix>
			<matrix name='U' rows='2' columns='2'>
			 -0.99983466908488394 -0.86212599414338453
			 0.018183357663555694 0.5066939611069794
			</matrix>
			<matrix name='P' rows='2' columns='2'>
			 -1.0075934900927315 -0.1624240173173962
			 0.0075672894342431298 1.4598199283790929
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
			 12.079563226520371
			 12.079563226520371
			</vector>
			<vector name='sum_e_cv2' length='2'>
			 0
			 0
			</vector>
			<scalar name='sum_e2'> 0 </scalar>
			<scalar name='SSp'> 2.169680748828843 </scalar>
			<vector name='n_data' length='2'>
			 78.782785366887083
			 78.782785366887083
			</vector>
			<integer name='trustworthy'> 1 </integer>
			<vector name='lambda' length='2'>
			 0.99900808520960394
			 0.99900808520960394
			</vector>
			<vector name='mean_x' length='2'>
			 0.27221219311317502
			 0.86364283378943696
			</vector>
			<vector name='var_x' length='2'>
			 0.041632683453910607
			 0.013598263555234425
			</vector>
			<scalar name='w'> 0 </scalar>
			<vector name='s' length='2'>
			 -0.23438657770094348
			 -0.24231378058845052
			</vector>
		</ReceptiveField>
		<ReceptiveField nReg='2'>
			<matrix name='D' rows='2' columns='2'>
			 25 0
			 0 25
			</matrix>
			<matrix name='M' rows='2' columns='2'>
			 5 0
			 0 5
			</matrix>
			<matrix name='alpha' rows='2' columns='2'>
			 50 50
			 50 50
			</matrix>
			<scalar name='beta0'> 0.24886869427045977 </scalar>
			<vector name='beta' length='2'>
			 1.4548869326730958
			 0.086578985537551792
			</vector>
			<vector name='c' length='2'>
			 0.40904801948807945
			 -0.96662793064734376
			</vector>
			<matrix name='SXresYres' rows='2' columns='2'>
			 -0.53249099041095171 -0.018996199448824365
			 0.040302831475985457 0.011089708867644019
			</matrix>
			<vector name='SSs2' length='2'>
			 0.3445382741537471
			 0.095031221960152512
			</vector>
			<vector name='SSYres' length='2'>
			 0.50126423287202726
			 0.008227706791703919
			</vector>
			<matrix name='SSXres' rows='2' columns='2'>
			 -0.35151403110090162 0.0047083236761928885
			 0.023306948030068251 0.10902553009166854
			</matrix>
			<matrix name='U' rows='2' columns='2'>
			 -0.99714796035314601 -0.86360883446709702
			 0.075471485764895915 0.50416245499876522
			</matrix>
			<matrix name='P' rows='2' columns='2'>
			 -1.02024668221343 0.04954501877464159
			 0.067646905375940133 1.1472601092868613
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
			 10.42986014688946
			 10.42986014688946
			</vector>
			<vector name='sum_e_cv2' length='2'>
			 0
			 0
			</vector>
			<scalar name='sum_e2'> 0 </scalar>
			<scalar name='SSp'> 3.6470562617937019 </scalar>
			<vector name='n_data' length='2'>
			 61.093861078229814
			 61.093861078229814
			</vector>
			<integer name='trustworthy'> 1 </integer>
			<vector name='lambda' length='2'>
			 0.99900621770455678
			 0.99900621770455678
			</vector>
			<vector name='mean_x' length='2'>
			 0.42990055428624907
			 -0.82616787723275309
			</vector>
			<vector name='var_x' length='2'>
			 0.035023624954706567
			 0.013575857953553152
			</vector>
			<scalar name='w'> 0.14931964650854801 </scalar>
			<vector name='s' length='2'>
			 0.39952056591349899
			 -0.058040158591069528
			</vector>
		</ReceptiveField>
		<ReceptiveField nReg='2'>
			<matrix name='D' rows='2' columns='2'>
			 25 0
			 0 25
			</matrix>
			<matrix name='M' rows='2' columns='2'>
			 5 0
			 0 5
			</matrix>
			<matrix name='alpha' rows='2' columns='2'>
			 50 50
			 50 50
			</matrix>
			<scalar name='beta0'> 0.0031687135278485267 </scalar>
			<vector name='beta' length='2'>
			 0.1573834014304441
			 0.17591929572628429
			</vector>
			<vector name='c' length='2'>
			 0.81131470521912941
			 0.90542901690017596
			</vector>
			<matrix name='SXresYres' rows='2' columns='2'>
			 -0.024678963433856425 -0.010396761212275009
			 -0.0021809486793330593 -0.016898606587985084
			</matrix>
			<vector name='SSs2' length='2'>
			 0.11418653459243551
			 0.095139900563434507
			</vector>
			<vector name='SSYres' length='2'>
			 0.017971065211712569
			 0.016736944302588118
			</vector>
			<matrix name='SSXres' rows='2' columns='2'>
			 -0.10302041615247834 -0.0070095114908732704
			 0.015486020848517142 -0.09340977503626624
			</matrix>
			<matrix name='U' rows='2' columns='2'>
			 -0.99611784983733831 -0.52401036920749799
			 -0.088029706550902309 -0.85171188377468465
			</matrix>
			<matrix name='P' rows='2' columns='2'>
			 -0.90221160069519357 -0.073675833686621103
			 0.13562037681405423 -0.98181493235832518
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
			 7.516482789346191
			 7.516482789346191
			</vector>
			<vector name='sum_e_cv2' length='2'>
			 0
			 0
			</vector>
			<scalar name='sum_e2'> 0 </scalar>
			<scalar name='SSp'> 1.8840373638477979 </scalar>
			<vector name='n_data' length='2'>
			 33.446152370996089
			 33.446152370996089
			</vector>
			<integer name='trustworthy'> 1 </integer>
			<vector name='lambda' length='2'>
			 0.99900336045202054
			 0.99900336045202054
			</vector>
			<vector name='mean_x' length='2'>
			 0.78774904398237255
			 0.78160033502725812
			</vector>
			<vector name='var_x' length='2'>
			 0.014658720176325015
			 0.010710225355837176
			</vector>
			<scalar name='w'> 0 </scalar>
			<vector name='s' length='2'>
			 0.32569910902981608
			 0.3902980820459156
			</vector>
		</ReceptiveField>
		<ReceptiveField nReg='2'>
			<matrix name='D' rows='2' columns='2'>
			 25 0
			 0 25
			</matrix>
			<matrix name='M' rows='2' columns='2'>
			 5 0
			 0 5
			</matrix>
			<matrix name='alpha' rows='2' columns='2'>
			 50 50
			 50 50
			</matrix>
			<scalar name='beta0'> 0.73441390975919785 </scalar>
			<vector name='beta' length='2'>
			 0.90846764652048373
			 0.75357538763570753
			</vector>
			<vector name='c' length='2'>
			 0.1600265092450841
			 -0.40847505300033671
			</vector>
			<matrix name='SXresYres' rows='2' columns='2'>
			 -0.36366959946254329 -0.14837991131336378
			 0.1280760076088496 -0.020615352289616987
			</matrix>
			<vector name='SSs2' length='2'>
			 0.33258176577562126
			 0.15703153057693431
			</vector>
			<vector name='SSYres' length='2'>
			 0.30213977402980541
			 0.11833509652554172
			</vector>
			<matrix name='SSXres' rows='2' columns='2'>
			 -0.25316891407775916 -0.12777381903472659
			 0.1563015707208833 -0.082509664119962869
			</matrix>
			<matrix name='U' rows='2' columns='2'>
			 -0.94321638046702838 -0.99048587657234455
			 0.33217895721836116 -0.13761441897822405
			</matrix>
			<matrix name='P' rows='2' columns='2'>
			 -0.76122307393292699 -0.81368256785936688
			 0.46996434202088311 -0.52543373815960481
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
			 11.339603474229895
			 11.339603474229895
			</vector>
			<vector name='sum_e_cv2' length='2'>
			 0
			 0
			</vector>
			<scalar name='sum_e2'> 0 </scalar>
			<scalar name='SSp'> 2.0545553842232782 </scalar>
			<vector name='n_data' length='2'>
			 63.908938162050767
			 63.908938162050767
			</vector>
			<integer name='trustworthy'> 1 </integer>
			<vector name='lambda' length='2'>
			 0.99900651280973296
			 0.99900651280973296
			</vector>
			<vector name='mean_x' length='2'>
			 0.14717630023367703
			 -0.42520435528029238
			</vector>
			<vector name='var_x' length='2'>
			 0.030257167301650699
			 0.034400320803994258
			</vector>
			<scalar name='w'> 0.032488020497845778 </scalar>
			<vector name='s' length='2'>
			 -0.044781068439505273
			 0.2214741673600934
			</vector>
		</ReceptiveField>
		<ReceptiveField nReg='2'>
			<matrix name='D' rows='2' columns='2'>
			 25 0
			 0 25
			</matrix>
			<matrix name='M' rows='2' columns='2'>
			 5 0
			 0 5
			</matrix>
			<matrix name='alpha' rows='2' columns='2'>
			 50 50
			 50 50
			</matrix>
			<scalar name='beta0'> 0.85469400604296519 </scalar>
			<vector name='beta' length='2'>
			 0.47508557733334539
			 0.47665143327790244
			</vector>
			<vector name='c' length='2'>
			 -0.042405206112353433
			 0.57936365790169697
			</vector>
			<matrix name='SXresYres' rows='2' columns='2'>
			 0.079853755549625829 0.054646766459637459
			 0.011355057950736677 0.004309580870213648
			</matrix>
			<vector name='SSs2' length='2'>
			 0.084858141952472932
			 0.031878102693179193
			</vector>
			<vector name='SSYres' length='2'>
			 0.040314879360925579
			 0.015194743338884023
			</vector>
			<matrix name='SSXres' rows='2' columns='2'>
			 0.081625849663435682 0.0083978690241384261
			 0.014496767603151561 0.053147021057749058
			</matrix>
			<matrix name='U' rows='2' columns='2'>
			 0.99004062450427377 0.99690478277712247
			 0.14078196557509604 0.078618407997736117
			</matrix>
			<matrix name='P' rows='2' columns='2'>
			 0.96190946190116233 0.26343691483041992
			 0.17083531726714996 1.6671952396062979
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
			 6.5102954987780812
			 6.5102954987780812
			</vector>
			<vector name='sum_e_cv2' length='2'>
			 0
			 0
			</vector>
			<scalar name='sum_e2'> 0 </scalar>
			<scalar name='SSp'> 1.9844380419125378 </scalar>
			<vector name='n_data' length='2'>
			 36.343272175957622
			 36.343272175957622
			</vector>
			<integer name='trustworthy'> 1 </integer>
			<vector name='lambda' length='2'>
			 0.99900365641428679
			 0.99900365641428679
			</vector>
			<vector name='mean_x' length='2'>
			 -0.062608953414525242
			 0.56833028447802059
			</vector>
			<vector name='var_x' length='2'>
			 0.017194918197620212
			 0.039194345701233105
			</vector>
			<scalar name='w'> 0 </scalar>
			<vector name='s' length='2'>
			 -0.44126934064807904
			 0.021012393468064695
			</vector>
		</ReceptiveField>
	</SubModel>
</LWPR>
